#include <gtest/gtest.h>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "pls4d/volume/objectness_target.hpp"
#include "pls4d/volume/volume_builder.hpp"

namespace pls4d::volume {
namespace {

TEST(VolumeRealDataTest, FourScanImportanceVolumeOfRealFramesMapsBackAndShrinksByTheGrid) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto seq = kitti::Sequence::open(root / "sequences" / "07");
  const LabelConfig cfg = LabelConfig::loadDefault();
  alignment::Aligner aligner;
  std::vector<alignment::AlignedScan> scans;
  std::vector<ScanPredictions> preds;
  std::vector<std::vector<std::uint32_t>> labels;
  for (std::size_t i = 0; i < 4; ++i) {
    const PointCloud cloud = seq.scan(i);
    labels.push_back(seq.labels(i));
    preds.push_back(groundTruthPredictions(cloud, labels.back(), cfg, 1.0f));
    scans.push_back(aligner.align({seq.id(), static_cast<FrameIndex>(i)}, cloud, seq.pose(i), seq.stamp(i)));
  }
  std::vector<WindowScan> window;
  for (int o = 0; o < 4; ++o) window.push_back({&scans[3 - o], &preds[3 - o], &labels[3 - o]});
  VolumeOptions opt;
  opt.strategy = Strategy::kImportance;
  const Volume v = VolumeBuilder(opt).build(window);
  const double mem = static_cast<double>(v.size()) / static_cast<double>(v.currentSize());
  EXPECT_GT(mem, 1.2);  // the paper's 1.3x for tau = 4, less the points beyond 51 m
  EXPECT_LT(mem, 1.31);
  for (std::size_t j = 0; j < v.size(); ++j) {
    const auto& s = scans[v.source_frame[j]];
    ASSERT_EQ(v.xyz[3 * j], s.world_points.xyz(v.source_index[j]).x());
    ASSERT_EQ(v.labels[j], labels[v.source_frame[j]][v.source_index[j]]);
  }
  const GridResult g = subsampleVolume(v, opt.voxel_size);
  EXPECT_LT(g.size(), v.size());
  EXPECT_GT(g.size(), v.size() / 3);
}

}  // namespace
}  // namespace pls4d::volume
