#pragma once
// Shared pieces of the network tests: a tiny architecture and a scene turned into tensors.
#include <string>

#include <torch/torch.h>

#include "pls4d/core/paths.hpp"
#include "pls4d/model/losses.hpp"
#include "pls4d/model/network.hpp"
#include "synthetic_scene.hpp"

namespace pls4d::model::testing {

inline Architecture tinyArchitecture() { return loadShippedArchitecture("tiny_test"); }

struct SceneTensors {
  PyramidTensors pyramid;
  torch::Tensor features;
  LossTargets targets;
};

// The scene's points are level 0 as they are (no subsampling), so targets stay aligned.
inline SceneTensors sceneTensors(const SyntheticScene& s, const Architecture& a) {
  SceneTensors st;
  st.pyramid = toTensors(buildPointPyramid(s.points, pyramidOptions(a, false, 1)));
  const auto n = static_cast<int64_t>(s.size());
  st.features = torch::ones({n, 2});
  auto coords = torch::empty({n, 4});
  for (int64_t i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    st.features[i][1] = s.sensor_z[u];
    for (int d = 0; d < 3; ++d) coords[i][d] = s.points[u][d];
    coords[i][3] = s.t[u];
  }
  st.targets.coords = coords;
  st.targets.labels = torch::tensor(s.labels, torch::kLong);
  st.targets.instances = torch::tensor(s.instances, torch::kLong);
  st.targets.objectness = torch::tensor(s.objectness, torch::kFloat);
  return st;
}

}  // namespace pls4d::model::testing
