#include "pls4d/pipeline/inference_backend.hpp"

namespace pls4d::pipeline {

model::NetworkInput networkInput(const volume::Volume& volume) {
  model::NetworkInput in;
  const std::size_t n = volume.size();
  in.xyzt.resize(n * 4);
  for (std::size_t i = 0; i < n; ++i) {
    in.xyzt[i * 4 + 0] = volume.xyz[i * 3 + 0];
    in.xyzt[i * 4 + 1] = volume.xyz[i * 3 + 1];
    in.xyzt[i * 4 + 2] = volume.xyz[i * 3 + 2];
    in.xyzt[i * 4 + 3] = volume.t[i];
  }
  in.sensor_z = volume.z_sensor;
  in.remission.resize(volume.remission.size());
  for (std::size_t i = 0; i < volume.remission.size(); ++i) in.remission[i] = volume::remissionValue(volume.remission[i]);
  return in;
}

}  // namespace pls4d::pipeline
