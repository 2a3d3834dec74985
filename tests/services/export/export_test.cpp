// `pls4d export` as a user runs it: on a synthetic sequence whose ground truth serves as the
// predictions, every scan's PCD and PLY file reads back through PCL's own readers with the
// promised fields and exactly the scan's values; bad input is exit 2 naming the file.
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/label_colors.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

constexpr int kFrames = 2;

using Result = testing::CommandResult;
Result run(const std::string& cmd, const fs::path& log) { return testing::runLogged(cmd, log); }

std::string pls4d() { return (testing::binaryDir() / "services" / "pls4d" / "pls4d").string(); }

// One synthetic sequence and its labels copied as predictions, shared by every test (read-only).
class ExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir("pls4d-export");
    const auto r = run(pls4d() + " synth --out " + data().string() + " --sequences 1 --frames " + std::to_string(kFrames),
                       tmp_->path() / "synth.log");
    ASSERT_EQ(r.rc, 0) << r.out;
    fs::create_directories(predictionDir());
    for (int i = 0; i < kFrames; ++i)
      fs::copy_file(labelFile(i), predictionDir() / labelFile(i).filename());
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }

  static fs::path data() { return tmp_->path() / "data"; }
  static fs::path predictions() { return tmp_->path() / "pred"; }
  static fs::path predictionDir() { return predictions() / "sequences" / "00" / "predictions"; }
  static fs::path scanFile(int i) { return data() / "sequences" / "00" / "velodyne" / (kitti::frameName(i) + ".bin"); }
  static fs::path labelFile(int i) { return data() / "sequences" / "00" / "labels" / (kitti::frameName(i) + ".label"); }

  // pls4d export into a fresh folder under the suite's; returns the run and the folder.
  std::pair<Result, fs::path> exportTo(const std::string& name, const std::string& args,
                                       const fs::path& preds = predictions()) const {
    const fs::path out = tmp_->path() / name;
    const auto r = run(pls4d() + " export --dataset " + data().string() + " --predictions " + preds.string() +
                           " --out " + out.string() + " " + args,
                       tmp_->path() / (name + ".log"));
    return {r, out};
  }

  // The fields every exported file has, and its values checked against the scan and labels.
  static void expectScanValues(const pcl::PCLPointCloud2& cloud, int frame, bool rgb_as_float) {
    const PointCloud scan = kitti::readScan(scanFile(frame));
    const auto labels = kitti::readLabels(labelFile(frame));
    const LabelConfig config = LabelConfig::loadDefault();
    ASSERT_EQ(cloud.width * cloud.height, scan.size());
    std::vector<std::string> names;
    for (const auto& f : cloud.fields) names.push_back(f.name);
    ASSERT_EQ(names, (std::vector<std::string>{"x", "y", "z", "intensity", "label", "instance", "rgb"}));
    using F = pcl::PCLPointField;
    const std::uint8_t rgb_type = rgb_as_float ? F::FLOAT32 : F::UINT32;
    const std::vector<std::uint8_t> types = {F::FLOAT32, F::FLOAT32, F::FLOAT32, F::FLOAT32,
                                             F::UINT32,  F::UINT32,  rgb_type};
    for (std::size_t k = 0; k < types.size(); ++k) {
      EXPECT_EQ(cloud.fields[k].datatype, types[k]) << names[k];
      EXPECT_EQ(cloud.fields[k].count, 1u) << names[k];
    }
    std::size_t bad = 0;
    std::set<std::uint32_t> instances;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const std::uint8_t* p = cloud.data.data() + i * cloud.point_step;
      float xyzi[4];
      std::uint32_t label = 0, instance = 0, rgb = 0;
      for (int k = 0; k < 4; ++k) std::memcpy(&xyzi[k], p + cloud.fields[k].offset, 4);
      std::memcpy(&label, p + cloud.fields[4].offset, 4);
      std::memcpy(&instance, p + cloud.fields[5].offset, 4);
      std::memcpy(&rgb, p + cloud.fields[6].offset, 4);
      const bool same = xyzi[0] == scan.xyz(i).x() && xyzi[1] == scan.xyz(i).y() && xyzi[2] == scan.xyz(i).z() &&
                        xyzi[3] == scan.remission(i) && label == labels[i] && instance == (labels[i] >> 16) &&
                        (rgb & 0xFFFFFFu) == interop::labelColorRgb(labels[i], config);
      if (!same && bad++ < 3) ADD_FAILURE() << "frame " << frame << " point " << i << " differs";
      if (instance != 0) instances.insert(instance);
    }
    EXPECT_EQ(bad, 0u);
    EXPECT_FALSE(instances.empty()) << "the synthetic scan should have thing instances";
  }

  static testing::TempDir* tmp_;
};

testing::TempDir* ExportTest::tmp_ = nullptr;

TEST_F(ExportTest, PcdFilesReadBackThroughPclsReaderWithEveryValue) {
  const auto [r, out] = exportTo("pcd", "--format pcd --sequences 0");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("export:"), std::string::npos) << r.out;  // progress lines
  for (int i = 0; i < kFrames; ++i) {
    const fs::path file = out / "sequences" / "00" / (kitti::frameName(i) + ".pcd");
    pcl::PCLPointCloud2 cloud;
    ASSERT_EQ(pcl::io::loadPCDFile(file.string(), cloud), 0) << file;
    std::ifstream in(file);
    std::string header((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(header.find("DATA binary\n"), std::string::npos) << "not binary PCD";
    expectScanValues(cloud, i, true);
    // The typed reader PCL users call: label and colour land in PointXYZRGBL.
    pcl::PointCloud<pcl::PointXYZRGBL> typed;
    ASSERT_EQ(pcl::io::loadPCDFile(file.string(), typed), 0);
    const auto labels = kitti::readLabels(labelFile(i));
    ASSERT_EQ(typed.size(), labels.size());
    EXPECT_EQ(typed[0].label, labels[0]);
    EXPECT_EQ(typed[0].rgba & 0xFFFFFFu, interop::labelColorRgb(labels[0], LabelConfig::loadDefault()));
  }
  for (const auto& e : fs::directory_iterator(out / "sequences" / "00"))
    EXPECT_EQ(e.path().extension(), ".pcd") << "left behind: " << e.path();  // no temporary files
}

TEST_F(ExportTest, PlyFilesReadBackThroughPclsPlyReader) {
  const auto [r, out] = exportTo("ply", "--format ply");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (int i = 0; i < kFrames; ++i) {
    const fs::path file = out / "sequences" / "00" / (kitti::frameName(i) + ".ply");
    pcl::PCLPointCloud2 cloud;
    ASSERT_EQ(pcl::PLYReader().read(file.string(), cloud), 0) << file;
    // PLY stores the colour as red, green, blue bytes; PCL's reader packs them back into rgb.
    expectScanValues(cloud, i, true);
  }
}

TEST_F(ExportTest, AMissingPredictionFileIsAnErrorNamingIt) {
  const fs::path preds = tmp_->path() / "pred-missing";
  fs::create_directories(preds / "sequences" / "00" / "predictions");
  fs::copy_file(labelFile(0), preds / "sequences" / "00" / "predictions" / "000000.label");
  const auto [r, out] = exportTo("missing", "", preds);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find((preds / "sequences" / "00" / "predictions" / "000001.label").string()), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("not found"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "sequences" / "00" / "000000.pcd")) << "checked before anything is written";
}

TEST_F(ExportTest, APredictionWithTheWrongCountIsAnErrorNamingIt) {
  const fs::path preds = tmp_->path() / "pred-short";
  const fs::path dir = preds / "sequences" / "00" / "predictions";
  fs::create_directories(dir);
  fs::copy_file(labelFile(0), dir / "000000.label");
  auto labels = kitti::readLabels(labelFile(1));
  labels.pop_back();
  kitti::writeLabels(dir / "000001.label", labels);
  const auto [r, out] = exportTo("short", "", preds);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find((dir / "000001.label").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::to_string(labels.size()) + " labels"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::to_string(labels.size() + 1) + " points"), std::string::npos) << r.out;
}

TEST_F(ExportTest, AnUnknownFormatIsAnError) {
  const auto [r, out] = exportTo("format", "--format xyz");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--format"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'xyz'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "sequences"));
}

TEST_F(ExportTest, ExportIsListedByPls4dWhichDoesNotLoadPcl) {
  const auto help = run(pls4d() + " --help", tmp_->path() / "help.log");
  EXPECT_EQ(help.rc, 0) << help.out;
  EXPECT_NE(help.out.find("export"), std::string::npos) << help.out;
  // What the dynamic loader maps: PCL's I/O (and VTK) only in pls4d-pcl, LibTorch not there.
  const auto light = run("LD_TRACE_LOADED_OBJECTS=1 " + pls4d(), tmp_->path() / "ldd.log");
  EXPECT_EQ(light.out.find("libpcl"), std::string::npos) << light.out;
  EXPECT_EQ(light.out.find("libvtk"), std::string::npos) << light.out;
  const auto heavy = run("LD_TRACE_LOADED_OBJECTS=1 " + pls4d() + "-pcl", tmp_->path() / "ldd-pcl.log");
  EXPECT_NE(heavy.out.find("libpcl_io"), std::string::npos) << heavy.out;
  EXPECT_EQ(heavy.out.find("libtorch"), std::string::npos) << heavy.out;
}

}  // namespace
}  // namespace pls4d
