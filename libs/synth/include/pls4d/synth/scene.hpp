#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "pls4d/core/pose.hpp"
#include "pls4d/synth/primitive.hpp"
#include "pls4d/synth/road.hpp"
#include "pls4d/synth/synth_options.hpp"

namespace pls4d::synth {

// One thing (car, person, ...): one instance id and one raw semantic id for the whole sequence.
struct ObjectInfo {
  std::uint32_t instance = 0;
  std::uint32_t semantic = 0;  // raw SemanticKITTI id; moving things use 252..259
  bool moving = false;
};

// A thing that drives or walks along the main road at constant speed (arc length
// s(t) = s0 + direction * speed * t at a constant lateral offset).
struct Mover {
  std::vector<Primitive> parts;  // in the object's frame: x forward, z up, origin on the ground
  double s0 = 0.0;
  double speed = 0.0;
  double lateral = 0.0;
  int direction = 1;
};

// A street scene: flat ground with classes from the road raster, static primitives and movers.
struct Scene {
  std::unique_ptr<Road> road;
  std::vector<Primitive> statics;   // stuff and parked things, world frame
  std::vector<Mover> movers;
  std::vector<ObjectInfo> objects;  // index = Primitive::object
  double ego_speed = 0.0;
  double ego_lateral = 0.0;
  double sensor_height = 0.0;

  // Every primitive at time t: statics first, then the movers' parts in order, so that an
  // index names the same primitive in every frame.
  void primitivesAt(double t, std::vector<Primitive>& out) const;
  std::size_t numPrimitives() const;
  // LiDAR to scene-world pose at time t (the ground is z = 0).
  Pose sensorPose(double t) const;
};

// Builds a scene for a drive of `duration` seconds; deterministic given the Rng state.
Scene buildScene(const SynthOptions& options, double duration, Rng& rng);

}  // namespace pls4d::synth
