#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>
#include <nanoflann.hpp>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::alignment {
namespace {

// Static structure (raw SemanticKITTI ids): building, fence, trunk, pole, traffic sign.
bool isStatic(std::uint32_t label) {
  const std::uint32_t s = semanticOf(label);
  return s == 50 || s == 51 || s == 71 || s == 80 || s == 81;
}

struct Cloud3 {
  std::vector<Eigen::Vector3f> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<Eigen::Index>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud3>, Cloud3, 3, std::uint32_t>;

// Static structure points seen within 25 m of the sensor (`sensor` = the raw scan): far away the scan
// lines are more than 10 cm apart and nearest-neighbour distances measure density, not alignment.
Cloud3 buildings(const PointCloud& cloud, const PointCloud& sensor, const std::vector<std::uint32_t>& labels) {
  Cloud3 c;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (isStatic(labels[i]) && sensor.xyz(i).norm() < 25.0f) c.pts.push_back(cloud.xyz(i));
  }
  return c;
}

double medianNearest(const Cloud3& a, const Cloud3& b) {
  Tree tree(3, a, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  std::vector<double> d;
  for (const auto& p : b.pts) {
    std::uint32_t idx = 0;
    float d2 = 0;
    tree.knnSearch(p.data(), 1, &idx, &d2);
    d.push_back(std::sqrt(d2));
  }
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

TEST(AlignmentRealDataTest, ConsecutiveFramesStaticStructureOverlapsAfterAlignment) {
  PLS4D_REQUIRE_REAL_DATA(root);
  // Sequences whose car moves 0.7 to 1.2 m between frames 0 and 1 (07 barely moves).
  for (const char* seq_name : {"00", "04", "06"}) {
    const auto seq = kitti::Sequence::open(root / "sequences" / seq_name);
    ASSERT_GE(seq.size(), 2u);
    Aligner aligner;
    const auto s0 = aligner.align({seq.id(), 0}, seq.scan(0), seq.pose(0), seq.stamp(0));
    const auto s1 = aligner.align({seq.id(), 1}, seq.scan(1), seq.pose(1), seq.stamp(1));
    const auto l0 = seq.labels(0), l1 = seq.labels(1);
    const PointCloud r0 = seq.scan(0), r1 = seq.scan(1);
    const Cloud3 a = buildings(s0.world_points, r0, l0), b = buildings(s1.world_points, r1, l1);
    ASSERT_GT(a.pts.size(), 1000u) << seq_name;
    ASSERT_GT(b.pts.size(), 1000u) << seq_name;
    const double aligned = medianNearest(a, b);
    const double raw = medianNearest(buildings(r0, r0, l0), buildings(r1, r1, l1));
    EXPECT_LT(aligned, 0.1) << seq_name;
    EXPECT_GT(raw, 2.0 * aligned) << seq_name;
    std::printf("sequence %s: median static-structure NN distance %.3f m aligned, %.3f m raw\n", seq_name, aligned, raw);
  }
}

}  // namespace
}  // namespace pls4d::alignment
