// Runs the built `pls4d render` and `pls4d eval --plot` on a small synthetic sequence (pls4d
// synth), and `pls4d plot-training` on a training log: the PNG files, decoded by pngjs, are the pictures the library draws; one test per kind
// of bad input (exit 2, message naming file or option).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/render/bar_chart.hpp"
#include "pls4d/render/frame_picture.hpp"
#include "pls4d/render/line_chart.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "png_check.hpp"

namespace pls4d::render {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct RunResult {
  int rc = -1;
  std::string out;  // stdout and stderr together
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

RunResult runCli(const std::vector<std::string>& args) {
  std::string cmd = quote(PLS4D_CLI_PATH);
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

constexpr std::size_t kFrames = 3;

// One synthetic sequence 00 and its ground truth copied as predictions, made once for all tests.
class RenderCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new pls4d::testing::TempDir("pls4d-render-cli");
    const auto r = runCli(
        {"synth", "--out", dataset().string(), "--sequences", "1", "--frames", std::to_string(kFrames), "--seed", "3"});
    ASSERT_EQ(r.rc, 0) << r.out;
    for (std::size_t i = 0; i < kFrames; ++i) {
      const auto name = kitti::frameName(static_cast<std::uint32_t>(i));
      const auto labels = kitti::readLabels(dataset() / "sequences/00/labels" / (name + ".label"));
      kitti::writePrediction(predictions(), "00", static_cast<FrameIndex>(i), labels);
    }
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static fs::path dataset() { return tmp_->path() / "kitti"; }
  static fs::path predictions() { return tmp_->path() / "pred"; }
  // A fresh folder per test, under the suite's.
  fs::path out(const std::string& name) const {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return tmp_->path() / (std::string(info->name()) + "-" + name);
  }
  RunResult render(const fs::path& out_dir, std::vector<std::string> extra, const fs::path& pred = predictions()) {
    std::vector<std::string> args{
        "render", "--dataset", dataset().string(), "--predictions", pred.string(), "--sequence",
        "0",      "--out",     out_dir.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runCli(args);
  }
  // What the library draws for frame i with the command's options and caption.
  static Image expectedPicture(std::size_t i, double extent, double resolution, bool with_gt) {
    const auto s = kitti::Dataset(dataset()).sequence("00");
    const auto cloud = s.scan(i);
    const auto gt = s.labels(i);
    const auto pred = kitti::readPrediction(predictions(), "00", static_cast<FrameIndex>(i), cloud.size());
    FramePictureOptions o;
    o.bev.extent_m = extent;
    o.bev.resolution_m = resolution;
    o.caption = "sequence 00  frame " + kitti::frameName(static_cast<std::uint32_t>(i)) + "  " +
                std::to_string(cloud.size()) + " points";
    return renderFramePicture(cloud, pred, with_gt ? &gt : nullptr, LabelConfig::loadDefault(), o);
  }

  static pls4d::testing::TempDir* tmp_;
};
pls4d::testing::TempDir* RenderCliTest::tmp_ = nullptr;

TEST_F(RenderCliTest, WritesTheAskedFramesAsTheLibraryDrawsThem) {
  PLS4D_REQUIRE_PNGJS();
  const fs::path dir = out("pics");
  const auto r = render(dir, {"--frames", "1-2", "--extent", "20", "--resolution", "0.2"});
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("render: wrote 2 pictures"));
  EXPECT_FALSE(fs::exists(dir / "00" / "000000.png"));
  for (std::size_t i : {1u, 2u}) {
    const fs::path file = dir / "00" / (kitti::frameName(static_cast<std::uint32_t>(i)) + ".png");
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
    const auto d = testing::decodeWithPngjs(file);
    ASSERT_TRUE(d);
    const Image expected = expectedPicture(i, 20.0, 0.2, true);
    EXPECT_EQ(d->width, 400);  // two 200-pixel views: prediction beside ground truth
    EXPECT_EQ(d->width, expected.width());
    EXPECT_EQ(d->height, expected.height());
    EXPECT_EQ(d->fnv1a, testing::fnv1a(expected));
  }
}

TEST_F(RenderCliTest, AllFramesByDefaultAndOneFrameAlone) {
  const auto all = render(out("all"), {"--extent", "10", "--resolution", "0.5"});
  ASSERT_EQ(all.rc, 0) << all.out;
  for (std::size_t i = 0; i < kFrames; ++i)
    EXPECT_TRUE(fs::exists(out("all") / "00" / (kitti::frameName(static_cast<std::uint32_t>(i)) + ".png")));
  const auto one = render(out("one"), {"--frames", "2", "--extent", "10", "--resolution", "0.5"});
  ASSERT_EQ(one.rc, 0) << one.out;
  EXPECT_TRUE(fs::exists(out("one") / "00" / "000002.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out("one") / "00"), fs::directory_iterator()), 1);
}

TEST_F(RenderCliTest, WithoutGroundTruthThePictureIsHalfAsWide) {
  PLS4D_REQUIRE_PNGJS();
  const auto r = render(out("pics"), {"--frames", "0", "--extent", "20", "--resolution", "0.2", "--no-ground-truth"});
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto d = testing::decodeWithPngjs(out("pics") / "00" / "000000.png");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->width, 200);
  EXPECT_EQ(d->fnv1a, testing::fnv1a(expectedPicture(0, 20.0, 0.2, false)));
}

TEST_F(RenderCliTest, ASequenceWithoutLabelsGivesThePredictionAlone) {
  PLS4D_REQUIRE_PNGJS();
  const fs::path unlabelled = out("kitti");
  fs::create_directories(unlabelled / "sequences");
  fs::copy(dataset() / "sequences" / "00", unlabelled / "sequences" / "00", fs::copy_options::recursive);
  fs::remove_all(unlabelled / "sequences" / "00" / "labels");
  const auto r =
      runCli({"render", "--dataset", unlabelled.string(), "--predictions", predictions().string(), "--sequence", "00",
              "--frames", "0", "--extent", "20", "--resolution", "0.2", "--out", out("pics").string()});
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("predictions only"));
  const auto d = testing::decodeWithPngjs(out("pics") / "00" / "000000.png");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->width, 200);
}

TEST_F(RenderCliTest, MissingPredictionFileIsNamedBeforeAnyPicture) {
  const fs::path pred = out("pred");
  fs::create_directories(pred);
  fs::copy(predictions(), pred, fs::copy_options::recursive);
  const fs::path missing = kitti::predictionPath(pred, "00", 2);
  fs::remove(missing);
  const auto r = render(out("pics"), {}, pred);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr(missing.string()));
  EXPECT_THAT(r.out, HasSubstr("missing prediction file"));
  EXPECT_FALSE(fs::exists(out("pics") / "00" / "000000.png"));
}

TEST_F(RenderCliTest, PredictionWithTheWrongPointCountIsNamed) {
  const fs::path pred = out("pred");
  for (std::size_t i = 0; i < kFrames; ++i)
    kitti::writePrediction(pred, "00", static_cast<FrameIndex>(i), {40, 40, 40});
  const auto r = render(out("pics"), {"--frames", "0"}, pred);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr(kitti::predictionPath(pred, "00", 0).string()));
}

TEST_F(RenderCliTest, BadFrameRangesAreRefused) {
  for (const std::string frames : {"2-1", "0-3", "7", "a-b", "1-", "-1", "1-2-3"}) {
    const auto r = render(out("pics"), {"--frames", frames});
    EXPECT_EQ(r.rc, 2) << frames << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr("--frames")) << frames;
  }
  const auto r = render(out("pics"), {"--frames", "0-3"});
  EXPECT_THAT(r.out, HasSubstr("which has frames 0-2"));
  EXPECT_FALSE(fs::exists(out("pics")));
}

TEST_F(RenderCliTest, MissingSequenceIsNamed) {
  const auto r = runCli({"render", "--dataset", dataset().string(), "--predictions", predictions().string(),
                         "--sequence", "05", "--out", out("pics").string()});
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("05"));
}

TEST_F(RenderCliTest, BadViewOptionsAreRefused) {
  const auto extent = render(out("pics"), {"--extent", "0"});
  EXPECT_EQ(extent.rc, 2) << extent.out;
  EXPECT_THAT(extent.out, HasSubstr("--extent"));
  const auto huge = render(out("pics"), {"--extent", "1000", "--resolution", "0.01"});
  EXPECT_EQ(huge.rc, 2) << huge.out;
  EXPECT_THAT(huge.out, HasSubstr("pixels"));
  const auto point = render(out("pics"), {"--point-size", "0"});
  EXPECT_NE(point.rc, 0);  // CLI11's range check: a usage error
}

TEST_F(RenderCliTest, OutputFolderThatIsAFileIsNamed) {
  const fs::path file = out("file");
  std::ofstream(file) << "x";
  const auto r = render(file, {"--frames", "0"});
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr(file.string()));
}

TEST_F(RenderCliTest, EvalPlotDrawsPerClassBars) {
  PLS4D_REQUIRE_PNGJS();
  const fs::path plots = out("plots");
  const auto r = runCli({"eval", "--dataset", dataset().string(), "--predictions", predictions().string(),
                         "--sequences", "00", "--output", out("report.txt").string(), "--plot", plots.string()});
  ASSERT_EQ(r.rc, 0) << r.out;
  const LabelConfig config = LabelConfig::loadDefault();
  std::vector<std::string> classes;
  for (int c = 1; c < config.numClasses(); ++c) classes.push_back(config.className(c));
  const std::vector<double> zeros(classes.size(), 0.0);
  const std::string frames = " (" + std::to_string(kFrames) + " frames; no bar: undefined)";
  const struct {
    const char* file;
    std::vector<BarSeries> series;
    std::string title;
  } charts[] = {
      {"per_class.png", {{"IoU", zeros}, {"S_assoc", zeros}, {"PQ", zeros}}, "per class: IoU, S_assoc, PQ" + frames},
      {"panoptic_per_class.png", {{"PQ", zeros}, {"SQ", zeros}, {"RQ", zeros}}, "per class: PQ, SQ, RQ" + frames},
  };
  for (const auto& c : charts) {
    ASSERT_TRUE(fs::is_regular_file(plots / c.file)) << c.file << "\n" << r.out;
    const auto d = testing::decodeWithPngjs(plots / c.file);
    ASSERT_TRUE(d);
    const auto expected = renderBarChart(classes, c.series, {c.title});
    EXPECT_EQ(d->width, expected.image.width()) << c.file;
    EXPECT_EQ(d->height, expected.image.height()) << c.file;
  }
}

TEST_F(RenderCliTest, EvalPlotDrawsWhatTheMetricsHold) {
  const fs::path plots = out("plots");
  const auto r =
      runCli({"eval", "--dataset", dataset().string(), "--predictions", predictions().string(), "--sequences", "00",
              "--metrics", "lstq", "--output", out("report.txt").string(), "--plot", plots.string()});
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(fs::is_regular_file(plots / "per_class.png"));   // IoU and S_assoc from LSTQ
  EXPECT_FALSE(fs::exists(plots / "panoptic_per_class.png"));  // no pq
}

TEST_F(RenderCliTest, EvalPlotWithoutPerClassFiguresIsRefused) {
  const auto r = runCli({"eval", "--dataset", dataset().string(), "--predictions", predictions().string(),
                         "--sequences", "00", "--metrics", "mots", "--plot", out("plots").string()});
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--plot"));
  EXPECT_FALSE(fs::exists(out("plots")));
}

TEST_F(RenderCliTest, EvalPlotIntoAFileIsRefused) {
  const fs::path file = out("file");
  std::ofstream(file) << "x";
  const auto r = runCli({"eval", "--dataset", dataset().string(), "--predictions", predictions().string(),
                         "--sequences", "00", "--plot", file.string()});
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr(file.string()));
}

// pls4d plot-training on a training log: the two pictures are the library's line charts of its
// curves, as pngjs decodes them.
TEST_F(RenderCliTest, PlotTrainingDrawsTheLossesAndTheValidationScores) {
  PLS4D_REQUIRE_PNGJS();
  const fs::path dir = out("train");
  fs::create_directories(dir);
  std::ofstream(dir / "train_log.jsonl") << "{\"iteration\": 10, \"loss\": 4.0, \"ce\": 3.0, \"it_per_s\": 2.0}\n"
                                          << "{\"iteration\": 20, \"loss\": 2.0, \"ce\": 1.5, \"it_per_s\": 2.0}\n"
                                          << "{\"iteration\": 20, \"val_s_cls\": 0.1, \"val_lstq\": 0.05}\n"
                                          << "{\"iteration\": 30, \"loss\": 1.0, \"ce\": 0.5, \"it_per_s\": 2.0}\n"
                                          << "{\"iteration\": 40, \"val_s_cls\": 0.3, \"val_lstq\": 0.2}\n";
  const auto r = runCli({"plot-training", dir.string(), "--out", out("plots").string()});
  ASSERT_EQ(r.rc, 0) << r.out;
  LineChartOptions o;
  o.x_label = "iteration";
  o.title = "training losses (log scale)";
  o.log_y = true;
  const auto losses = renderLineChart({{"ce", {10, 20, 30}, {3.0, 1.5, 0.5}}, {"loss", {10, 20, 30}, {4.0, 2.0, 1.0}}}, o);
  o.title = "validation scores";
  o.log_y = false;
  const auto scores = renderLineChart({{"val_lstq", {20, 40}, {0.05, 0.2}}, {"val_s_cls", {20, 40}, {0.1, 0.3}}}, o);
  for (const auto& [file, chart] : {std::pair{"losses.png", &losses}, std::pair{"validation.png", &scores}}) {
    const auto d = testing::decodeWithPngjs(out("plots") / file);
    ASSERT_TRUE(d) << file;
    EXPECT_EQ(d->width, chart->image.width()) << file;
    EXPECT_EQ(d->height, chart->image.height()) << file;
    EXPECT_EQ(d->fnv1a, testing::fnv1a(chart->image)) << file;
  }
}

TEST_F(RenderCliTest, PlotTrainingNamesABadLogLineAndAMissingLog) {
  const fs::path dir = out("train");
  fs::create_directories(dir);
  std::ofstream(dir / "train_log.jsonl") << "{\"iteration\": 10, \"loss\": 4.0}\n{\"loss\": 2.0}\n";
  auto r = runCli({"plot-training", (dir / "train_log.jsonl").string()});
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr((dir / "train_log.jsonl").string() + ":2"));
  EXPECT_FALSE(fs::exists(dir / "losses.png"));
  r = runCli({"plot-training", (dir / "absent.jsonl").string()});
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("absent.jsonl"));
}

}  // namespace
}  // namespace pls4d::render
