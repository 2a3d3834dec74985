// Runs the built `pls4d eval` on small hand-written datasets: the report's numbers, formats and
// selections, and one test per kind of bad input (non-zero exit, message naming file and problem).
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frame_builder.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::metrics::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct RunResult {
  int rc = -1;
  std::string out;  // stdout and stderr together
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

RunResult runEval(const std::vector<std::string>& args) {
  std::string cmd = quote(PLS4D_CLI_PATH) + " eval";
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " 2>&1";
  RunResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Frames of one sequence as ground truth and prediction label arrays.
struct SeqData {
  SequenceId id;
  std::vector<FrameBuilder> frames;
};

// Sequence 08 (the default config's valid split): two frames with cars 1 and 2 (40 points
// each) on 20 road points; the prediction swaps the car ids in frame 1 when `swap` is set.
SeqData twoCars(bool swap) {
  SeqData s{"08", {}};
  for (int f = 0; f < 2; ++f) {
    const bool sw = swap && f == 1;
    FrameBuilder b;
    b.add(40, kCar, 1, kCar, sw ? 2 : 1).add(40, kCar, 2, kCar, sw ? 1 : 2).same(20, kRoad, 0);
    s.frames.push_back(b);
  }
  return s;
}

// Sequence 01: three frames of road and building only, predicted exactly.
SeqData stuffOnly() {
  SeqData s{"01", {}};
  for (int f = 0; f < 3; ++f) {
    FrameBuilder b;
    b.same(30 + f, kRoad, 0).same(20, kBuilding, 0);
    s.frames.push_back(b);
  }
  return s;
}

void writeSeq(const fs::path& dataset, const fs::path& predictions, const SeqData& s) {
  const fs::path dir = dataset / "sequences" / s.id;
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    const auto& b = s.frames[f];
    PointCloud cloud;
    for (std::size_t i = 0; i < b.gt.size(); ++i) cloud.push_back(static_cast<float>(i), 0.f, 0.f, 0.5f);
    const std::string name = kitti::frameName(static_cast<std::uint32_t>(f));
    kitti::writeScan(dir / "velodyne" / (name + ".bin"), cloud);
    kitti::writeLabels(dir / "labels" / (name + ".label"), b.gt);
    kitti::writePrediction(predictions, s.id, static_cast<FrameIndex>(f), b.pred);
  }
}

class EvalCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    writeSeq(dataset(), pred("gt"), twoCars(false));
    writeSeq(dataset(), pred("swapped"), twoCars(true));
    writeSeq(dataset(), pred("gt"), stuffOnly());
    writeSeq(dataset(), pred("swapped"), stuffOnly());
  }
  fs::path dataset() const { return tmp_.path() / "kitti"; }
  fs::path pred(const std::string& name) const { return tmp_.path() / name; }
  fs::path file(const std::string& name) const { return tmp_.path() / name; }

  // Runs eval with JSON output to a file and parses it; fails the test on a non-zero exit.
  nlohmann::json evalJson(const std::string& predictions, std::vector<std::string> extra) {
    const fs::path out = file("report.json");
    std::vector<std::string> args{"--dataset", dataset().string(), "--predictions", pred(predictions).string(),
                                  "--format", "json", "--output", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = runEval(args);
    EXPECT_EQ(r.rc, 0) << r.out;
    return nlohmann::json::parse(readText(out));
  }
  RunResult evalBad(const std::string& predictions, std::vector<std::string> extra) {
    std::vector<std::string> args{"--dataset", dataset().string(), "--predictions", pred(predictions).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runEval(args);
  }
  // The default label config with the split section replaced.
  fs::path labelConfigWithSplit(const std::string& split_yaml) const {
    std::string text = readText(configPath("semantic-kitti.yaml"));
    text = text.substr(0, text.find("\nsplit:")) + "\nsplit:\n" + split_yaml;
    const fs::path p = file("labels.yaml");
    std::ofstream(p) << text;
    return p;
  }

  pls4d::testing::TempDir tmp_{"pls4d-eval-cli"};
};

TEST_F(EvalCliTest, GroundTruthAsPredictionScoresLstqOneAtMinInstPointsZero) {
  const auto j = evalJson("gt", {"--sequences", "08", "--min-inst-points", "0"});
  EXPECT_EQ(j["frames"], 2);
  EXPECT_EQ(j["points"], 200);
  EXPECT_DOUBLE_EQ(j["lstq"]["lstq"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["lstq"]["s_assoc"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["lstq"]["s_cls"].get<double>(), 1.0);
  // mIoU averages all 19 classes (absent ones count 0), so check the two present ones.
  EXPECT_DOUBLE_EQ(j["panoptic"]["iou_per_class"][1].get<double>(), 1.0);  // car
  EXPECT_DOUBLE_EQ(j["panoptic"]["iou_per_class"][9].get<double>(), 1.0);  // road
}

TEST_F(EvalCliTest, SwappedIdsLowerAssociationAsComputedByHand) {
  // Tubes g1, g2 of 80 points; p1 = g1 of frame 0 + g2 of frame 1 (80), p2 likewise.
  // |p ∩ g| = 40, IoU = 40 / (80 + 80 - 40) = 1/3, per tube (1/80)(40/3 + 40/3) = 1/3 (eq. 3).
  const double s_assoc = (1.0 / 80.0) * (40.0 * (40.0 / 120.0) + 40.0 * (40.0 / 120.0));
  const auto j = evalJson("swapped", {"--sequences", "08", "--min-inst-points", "0"});
  EXPECT_NEAR(j["lstq"]["s_assoc"].get<double>(), s_assoc, 1e-12);
  EXPECT_DOUBLE_EQ(j["lstq"]["s_cls"].get<double>(), 1.0);  // semantics untouched
  EXPECT_NEAR(j["lstq"]["lstq"].get<double>(), std::sqrt(s_assoc), 1e-12);
}

TEST_F(EvalCliTest, DefaultMinInstPointsComesFromConfig) {
  // 40-point segments are not more than the configured 50: no thing tubes, S_assoc undefined.
  const auto j = evalJson("gt", {"--sequences", "08"});
  EXPECT_TRUE(j["lstq"]["s_assoc"].is_null());
}

TEST_F(EvalCliTest, TextReportShowsPercentTables) {
  const auto r = evalBad("swapped", {"--sequences", "08", "--min-inst-points", "0"});
  ASSERT_EQ(r.rc, 0) << r.out;
  char lstq[32];
  std::snprintf(lstq, sizeof lstq, "%.2f", 100.0 * std::sqrt(1.0 / 3.0));
  EXPECT_THAT(r.out, HasSubstr("pls4d eval: 2 frames, 200 points"));
  EXPECT_THAT(r.out, HasSubstr("4D panoptic (LSTQ, %)"));
  EXPECT_THAT(r.out, HasSubstr(lstq));
  EXPECT_THAT(r.out, HasSubstr("Tracking (%)"));
  EXPECT_THAT(r.out, HasSubstr("car"));
}

TEST_F(EvalCliTest, MarkdownReportHasTables) {
  const fs::path out = file("report.md");
  const auto r = evalBad("gt", {"--sequences", "08", "--min-inst-points", "0", "--format", "markdown", "--output",
                                out.string()});
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string md = readText(out);
  EXPECT_THAT(md, HasSubstr("**pls4d eval**: 2 frames"));
  EXPECT_THAT(md, HasSubstr("### 4D panoptic (LSTQ, %)"));
  EXPECT_THAT(md, HasSubstr("| LSTQ |"));
  EXPECT_THAT(md, HasSubstr("|:---|"));
  EXPECT_THAT(md, HasSubstr("| 100.00 |"));
}

TEST_F(EvalCliTest, JsonOnStdoutIsNotMixedWithLogLines) {
  const fs::path err = file("stderr.txt");
  const std::string cmd = quote(PLS4D_CLI_PATH) + " eval --dataset " + quote(dataset().string()) + " --predictions " +
                          quote(pred("gt").string()) + " --sequences 08 --format json --progress-every 0 2>" +
                          quote(err.string());
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  ASSERT_EQ(pclose(pipe), 0);
  EXPECT_EQ(nlohmann::json::parse(out)["frames"], 2);
  EXPECT_THAT(readText(err), HasSubstr("eval:"));
}

TEST_F(EvalCliTest, ProgressLineReportsFramesDone) {
  const auto r = evalBad("gt", {"--sequences", "08,01", "--progress-every", "0"});
  ASSERT_EQ(r.rc, 0) << r.out;
  // The two sequences are scored in two threads: every count appears once, in order, each
  // naming the sequence of the frame just scored.
  for (int done = 1; done <= 4; ++done) EXPECT_THAT(r.out, HasSubstr("eval: " + std::to_string(done) + "/5 frames (sequence 0"));
  EXPECT_THAT(r.out, Not(HasSubstr("eval: 5/5 frames")));
  EXPECT_THAT(r.out, HasSubstr("frames/s"));
}

TEST_F(EvalCliTest, SequencesSelectWhatIsScored) {
  EXPECT_EQ(evalJson("gt", {"--sequences", "1"})["frames"], 3);
  EXPECT_EQ(evalJson("gt", {"--sequences", "08,01"})["frames"], 5);
  EXPECT_EQ(evalJson("gt", {"--sequences", "8,1"})["points"], 200 + 50 * 3 + 0 + 1 + 2);
}

TEST_F(EvalCliTest, DefaultIsTheValidSplit) { EXPECT_EQ(evalJson("gt", {})["frames"], 2); }

TEST_F(EvalCliTest, SplitComesFromTheDataConfig) {
  const fs::path cfg = labelConfigWithSplit("  train:\n    - 1\n  valid:\n    - 8\n    - 1\n  test:\n    - 1\n");
  EXPECT_EQ(evalJson("gt", {"--data-cfg", cfg.string(), "--split", "train"})["frames"], 3);
  EXPECT_EQ(evalJson("gt", {"--data-cfg", cfg.string()})["frames"], 5);
}

TEST_F(EvalCliTest, MetricsSubsetsLeaveOthersOut) {
  const auto l = evalJson("gt", {"--sequences", "08", "--metrics", "lstq"});
  EXPECT_TRUE(l.contains("lstq"));
  EXPECT_FALSE(l.contains("panoptic"));
  EXPECT_FALSE(l.contains("mots"));
  const auto pm = evalJson("gt", {"--sequences", "08", "--metrics", "pq,mots"});
  EXPECT_FALSE(pm.contains("lstq"));
  EXPECT_TRUE(pm.contains("panoptic"));
  EXPECT_TRUE(pm.contains("mots"));
  const auto r = evalBad("gt", {"--sequences", "08", "--metrics", "mots"});
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("Tracking (%)"));
  EXPECT_THAT(r.out, Not(HasSubstr("LSTQ")));
}

// --- bad input: non-zero exit, message naming the file or option and the problem ---

TEST_F(EvalCliTest, MissingPredictionFileIsNamed) {
  const fs::path missing = kitti::predictionPath(pred("gt"), "08", 1);
  fs::remove(missing);
  const auto r = evalBad("gt", {"--sequences", "08"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(missing.string()));
  EXPECT_THAT(r.out, HasSubstr("missing prediction file"));
}

TEST_F(EvalCliTest, MissingPredictionsFolderIsNamed) {
  const auto r = evalBad("nowhere", {"--sequences", "08"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr((pred("nowhere") / "sequences" / "08" / "predictions").string()));
  EXPECT_THAT(r.out, HasSubstr("predictions folder not found"));
}

TEST_F(EvalCliTest, PredictionForAFrameTheSequenceLacksIsNamed) {
  const fs::path extra = kitti::predictionPath(pred("gt"), "08", 2);
  kitti::writeLabels(extra, twoCars(false).frames[0].pred);
  const auto r = evalBad("gt", {"--sequences", "08"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(extra.string()));
  EXPECT_THAT(r.out, HasSubstr("prediction for no frame of sequence 08"));
}

TEST_F(EvalCliTest, PredictionLabelCountMismatchIsNamed) {
  const fs::path bad = kitti::predictionPath(pred("gt"), "08", 1);
  auto labels = twoCars(false).frames[1].pred;
  labels.pop_back();
  kitti::writeLabels(bad, labels);
  const auto r = evalBad("gt", {"--sequences", "08"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(bad.string()));
  EXPECT_THAT(r.out, HasSubstr("has " + std::to_string(labels.size()) + " labels but the scan has " +
                               std::to_string(labels.size() + 1) + " points"));
}

TEST_F(EvalCliTest, UnknownLabelIdInPredictionIsNamed) {
  const fs::path bad = kitti::predictionPath(pred("gt"), "08", 0);
  auto labels = twoCars(false).frames[0].pred;
  labels[7] = encodeLabel(7, 0);  // raw id 7 is not in learning_map
  kitti::writeLabels(bad, labels);
  const auto r = evalBad("gt", {"--sequences", "08"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(bad.string()));
  EXPECT_THAT(r.out, HasSubstr("unknown label id 7 at point 7"));
}

TEST_F(EvalCliTest, MissingDatasetRootIsNamed) {
  const fs::path root = file("no-such-root");
  const auto r = runEval({"--dataset", root.string(), "--predictions", pred("gt").string(), "--sequences", "08"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(root.string()));
  EXPECT_THAT(r.out, HasSubstr("no sequences/ folder"));
}

TEST_F(EvalCliTest, UnknownSequenceIsNamed) {
  const auto r = evalBad("gt", {"--sequences", "08,42"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr("sequence '42' not found"));
  EXPECT_THAT(r.out, HasSubstr(dataset().string()));
}

TEST_F(EvalCliTest, RepeatedOrEmptySequenceListIsRejected) {
  const auto twice = evalBad("gt", {"--sequences", "8,08"});
  EXPECT_NE(twice.rc, 0);
  EXPECT_THAT(twice.out, HasSubstr("--sequences: sequence 08 listed twice"));
  const auto empty = evalBad("gt", {"--sequences", ","});
  EXPECT_NE(empty.rc, 0);
  EXPECT_THAT(empty.out, HasSubstr("--sequences: no sequence"));
}

TEST_F(EvalCliTest, UnknownSplitIsNamed) {
  const auto r = evalBad("gt", {"--split", "holdout"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr("semantic-kitti.yaml: split"));
  EXPECT_THAT(r.out, HasSubstr("no split named 'holdout'"));
}

TEST_F(EvalCliTest, BadMetricsWordIsNamed) {
  const auto r = evalBad("gt", {"--sequences", "08", "--metrics", "lstq,motsa"});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr("--metrics"));
  EXPECT_THAT(r.out, HasSubstr("unknown metric 'motsa'"));
}

TEST_F(EvalCliTest, MissingDataConfigIsNamed) {
  const fs::path cfg = file("absent.yaml");
  const auto r = evalBad("gt", {"--sequences", "08", "--data-cfg", cfg.string()});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(cfg.string()));
  EXPECT_THAT(r.out, HasSubstr("cannot open label configuration"));
}

TEST_F(EvalCliTest, MalformedDataConfigIsNamed) {
  const fs::path cfg = file("broken.yaml");
  std::ofstream(cfg) << "labels: [0: unlabeled\n";
  const auto r = evalBad("gt", {"--sequences", "08", "--data-cfg", cfg.string()});
  EXPECT_NE(r.rc, 0);
  EXPECT_THAT(r.out, HasSubstr(cfg.string()));
}

TEST_F(EvalCliTest, UnwritableOutputIsNamed) {
  const fs::path blocker = file("a-file");  // a regular file where the report's folder should be
  std::ofstream(blocker) << "x";
  const fs::path out = blocker / "report.json";
  const auto r = evalBad("gt", {"--sequences", "08", "--output", out.string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_THAT(r.out, HasSubstr(out.string()));
  EXPECT_THAT(r.out, HasSubstr("cannot create its folder"));
}

TEST_F(EvalCliTest, TheReportsFolderIsCreated) {
  const fs::path out = file("new-dir") / "report.json";
  const auto r = evalBad("gt", {"--sequences", "08", "--output", out.string()});
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(fs::is_regular_file(out));
}

TEST_F(EvalCliTest, HelpListsEveryOption) {
  const auto r = runEval({"--help"});
  EXPECT_EQ(r.rc, 0);
  for (const char* o : {"--dataset", "--predictions", "--sequences", "--split", "--data-cfg", "--config",
                        "--min-inst-points", "--metrics", "--format", "--output", "--progress-every", "Exit status"})
    EXPECT_THAT(r.out, HasSubstr(o));
}

}  // namespace
}  // namespace pls4d::metrics::testing
