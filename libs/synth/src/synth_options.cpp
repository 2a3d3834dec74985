#include "pls4d/synth/synth_options.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d::synth {
namespace {

// One YAML mapping whose keys must all be read: a key left over is a typo and an error.
class Section {
 public:
  Section(const YAML::Node& parent, const std::string& name, const std::string& source)
      : where_(source + ": " + name) {
    node_ = parent[name];
    if (!node_) throw Error(ErrorCode::kConfig, source, "missing section '" + name + "'");
    if (!node_.IsMap()) throw Error(ErrorCode::kConfig, where_, "section must be a mapping");
  }
  ~Section() = default;

  template <typename T>
  void read(const std::string& key, T& out) {
    const YAML::Node v = node_[key];
    if (!v) throw Error(ErrorCode::kConfig, where_ + "." + key, "missing key");
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      throw Error(ErrorCode::kConfig, where_ + "." + key,
                  "not a valid value: '" + (v.IsScalar() ? v.Scalar() : std::string("<non-scalar>")) + "'");
    }
    used_.insert(key);
  }

  void read12(const std::string& key, std::array<double, 12>& out) {
    std::vector<double> v;
    read(key, v);
    if (v.size() != 12) throw Error(ErrorCode::kConfig, where_ + "." + key, "needs 12 numbers (3x4 row-major)");
    for (std::size_t i = 0; i < 12; ++i) out[i] = v[i];
  }

  // Call after reading: rejects keys nobody asked for.
  void finish() const {
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!used_.count(key)) throw Error(ErrorCode::kConfig, where_ + "." + key, "unknown key");
    }
  }

  const YAML::Node& node() const { return node_; }
  const std::string& where() const { return where_; }

 private:
  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};

void check(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw Error(ErrorCode::kInvalidArgument, where, what);
}

}  // namespace

void validate(const SynthOptions& o, const std::string& src) {
  check(o.frames >= 1, src + ": sequence.frames", "must be >= 1");
  check(o.num_threads >= 1 && o.num_threads <= 256, src + ": sequence.num_threads", "must be in 1..256");
  const auto& s = o.sensor;
  check(s.num_beams >= 1 && s.num_beams <= 1024, src + ": sensor.num_beams", "must be in 1..1024");
  check(s.azimuth_steps >= 1 && s.azimuth_steps <= 100000, src + ": sensor.azimuth_steps", "must be in 1..100000");
  check(s.elevation_max_deg > s.elevation_min_deg && s.elevation_max_deg < 90 && s.elevation_min_deg > -90,
        src + ": sensor.elevation_max_deg", "needs -90 < elevation_min_deg < elevation_max_deg < 90");
  check(s.max_range > s.min_range && s.min_range >= 0 && s.max_range <= 1000, src + ": sensor.max_range",
        "needs 0 <= min_range < max_range <= 1000");
  check(s.height > 0, src + ": sensor.height", "must be > 0");
  check(s.rate_hz > 0, src + ": sensor.rate_hz", "must be > 0");
  check(s.range_noise_sigma >= 0, src + ": sensor.range_noise_sigma", "must be >= 0");
  check(s.dropout_probability >= 0 && s.dropout_probability < 1, src + ": sensor.dropout_probability",
        "must be in [0, 1)");
  check(s.remission_noise_sigma >= 0, src + ": sensor.remission_noise_sigma", "must be >= 0");
  check(o.ego.speed >= 0, src + ": ego.speed", "must be >= 0");
  const auto& r = o.road;
  check(std::abs(o.ego.lane_offset) < r.lane_width, src + ": ego.lane_offset", "must lie on the road (|x| < lane_width)");
  check(r.lane_width > 0 && r.parking_width > 0 && r.sidewalk_width > 0 && r.parking_lot_depth > 0,
        src + ": road", "widths and depths must be > 0");
  check(r.stretch_length >= 10, src + ": road.stretch_length", "must be >= 10");
  check(r.max_curvature >= 0 && r.max_curvature <= 0.05, src + ": road.max_curvature", "must be in [0, 0.05]");
  check(r.curvature_wavelength > 0, src + ": road.curvature_wavelength", "must be > 0");
  check(r.side_road_spacing > 0 && r.side_road_length > 0, src + ": road.side_road_spacing", "must be > 0");
  check(r.margin >= 0, src + ": road.margin", "must be >= 0");
  check(r.ground_cell >= 0.05 && r.ground_cell <= 2, src + ": road.ground_cell", "must be in [0.05, 2]");
  for (double p : {r.parking_probability, r.parking_lot_probability, o.objects.building_probability,
                   o.objects.fence_probability, o.objects.parked_car_fill, o.objects.parked_truck_share,
                   o.objects.parked_other_vehicle_share})
    check(p >= 0 && p <= 1, src + ": probabilities", "probabilities and shares must be in [0, 1]");
  const auto& b = o.objects;
  for (double d : {b.trees_per_100m, b.bushes_per_100m, b.poles_per_100m, b.signs_per_100m,
                   b.parked_bicycles_per_100m, b.parked_motorcycles_per_100m, b.standing_persons_per_100m,
                   b.moving_cars_per_100m, b.moving_trucks_per_100m, b.moving_other_vehicles_per_100m,
                   b.walking_persons_per_100m, b.bicyclists_per_100m, b.motorcyclists_per_100m})
    check(d >= 0 && d <= 1000, src + ": objects", "densities must be in [0, 1000]");
  check(o.remission_instance_spread >= 0, src + ": remission_instance_spread", "must be >= 0");
  for (const auto& [raw, value] : o.remission)
    check(value >= 0 && value <= 1, src + ": remission." + std::to_string(raw), "must be in [0, 1]");
}

SynthOptions parseSynthOptions(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("YAML syntax: ") + e.what());
  }
  if (!root.IsMap()) throw Error(ErrorCode::kConfig, source, "top level must be a mapping");

  SynthOptions o;
  {
    Section s(root, "sequence", source);
    s.read("seed", o.seed);
    s.read("frames", o.frames);
    s.read("num_threads", o.num_threads);
    s.finish();
  }
  {
    Section s(root, "sensor", source);
    auto& v = o.sensor;
    s.read("num_beams", v.num_beams);
    s.read("elevation_max_deg", v.elevation_max_deg);
    s.read("elevation_min_deg", v.elevation_min_deg);
    s.read("azimuth_steps", v.azimuth_steps);
    s.read("max_range", v.max_range);
    s.read("min_range", v.min_range);
    s.read("height", v.height);
    s.read("rate_hz", v.rate_hz);
    s.read("range_noise_sigma", v.range_noise_sigma);
    s.read("dropout_probability", v.dropout_probability);
    s.read("remission_noise_sigma", v.remission_noise_sigma);
    s.finish();
  }
  {
    Section s(root, "ego", source);
    s.read("speed", o.ego.speed);
    s.read("lane_offset", o.ego.lane_offset);
    s.finish();
  }
  {
    Section s(root, "road", source);
    auto& v = o.road;
    s.read("lane_width", v.lane_width);
    s.read("parking_width", v.parking_width);
    s.read("sidewalk_width", v.sidewalk_width);
    s.read("stretch_length", v.stretch_length);
    s.read("parking_probability", v.parking_probability);
    s.read("parking_lot_probability", v.parking_lot_probability);
    s.read("parking_lot_depth", v.parking_lot_depth);
    s.read("max_curvature", v.max_curvature);
    s.read("curvature_wavelength", v.curvature_wavelength);
    s.read("side_road_spacing", v.side_road_spacing);
    s.read("side_road_length", v.side_road_length);
    s.read("margin", v.margin);
    s.read("ground_cell", v.ground_cell);
    s.finish();
  }
  {
    Section s(root, "objects", source);
    auto& v = o.objects;
    s.read("building_probability", v.building_probability);
    s.read("fence_probability", v.fence_probability);
    s.read("trees_per_100m", v.trees_per_100m);
    s.read("bushes_per_100m", v.bushes_per_100m);
    s.read("poles_per_100m", v.poles_per_100m);
    s.read("signs_per_100m", v.signs_per_100m);
    s.read("parked_car_fill", v.parked_car_fill);
    s.read("parked_bicycles_per_100m", v.parked_bicycles_per_100m);
    s.read("parked_motorcycles_per_100m", v.parked_motorcycles_per_100m);
    s.read("standing_persons_per_100m", v.standing_persons_per_100m);
    s.read("moving_cars_per_100m", v.moving_cars_per_100m);
    s.read("moving_trucks_per_100m", v.moving_trucks_per_100m);
    s.read("moving_other_vehicles_per_100m", v.moving_other_vehicles_per_100m);
    s.read("walking_persons_per_100m", v.walking_persons_per_100m);
    s.read("bicyclists_per_100m", v.bicyclists_per_100m);
    s.read("motorcyclists_per_100m", v.motorcyclists_per_100m);
    s.read("parked_truck_share", v.parked_truck_share);
    s.read("parked_other_vehicle_share", v.parked_other_vehicle_share);
    s.finish();
  }
  {
    Section s(root, "calibration", source);
    s.read12("Tr", o.calibration.velo_to_cam);
    for (const char* p : {"P0", "P1", "P2", "P3"}) s.read12(p, o.calibration.projections[p]);
    s.finish();
  }
  {
    const YAML::Node spread = root["remission_instance_spread"];
    if (!spread) throw Error(ErrorCode::kConfig, source + ": remission_instance_spread", "missing key");
    try {
      o.remission_instance_spread = spread.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(ErrorCode::kConfig, source + ": remission_instance_spread", "not a number");
    }
    Section s(root, "remission", source);
    for (const auto& kv : s.node()) {
      const std::string where = s.where() + "." + kv.first.Scalar();
      try {
        const auto raw = kv.first.as<std::uint32_t>();
        if (raw > 0xFFFF) throw Error(ErrorCode::kConfig, where, "raw id outside 0..65535");
        o.remission[raw] = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw Error(ErrorCode::kConfig, where, "needs 'raw id: remission'");
      }
    }
  }
  for (const auto& kv : root) {
    static const std::set<std::string> kKnown = {"sequence", "sensor", "ego", "road", "objects",
                                                 "calibration", "remission", "remission_instance_spread"};
    const auto key = kv.first.as<std::string>();
    if (!kKnown.count(key)) throw Error(ErrorCode::kConfig, source + ": " + key, "unknown section");
  }
  try {
    validate(o, source);
  } catch (const Error& e) {
    throw Error(ErrorCode::kConfig, e.where(), e.message());  // a bad value in a file is a config error
  }
  return o;
}

SynthOptions loadSynthOptions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open synth configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseSynthOptions(ss.str(), path);
}

SynthOptions loadDefaultSynthOptions() { return loadSynthOptions(configPath("synth.yaml")); }

}  // namespace pls4d::synth
