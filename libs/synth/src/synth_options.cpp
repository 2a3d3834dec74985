#include "pls4d/synth/synth_options.hpp"

#include <fstream>
#include <sstream>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::synth {
namespace {

// Tr and P0..P3 of calib.txt: 12 numbers each.
std::array<double, 12> read12(yaml::YamlSection& s, const std::string& key) {
  const auto v = s.get<std::vector<double>>(key);
  if (v.size() != 12) throw Error(ErrorCode::kConfig, s.where(key), "needs 12 numbers (3x4 row-major)");
  std::array<double, 12> out{};
  for (std::size_t i = 0; i < 12; ++i) out[i] = v[i];
  return out;
}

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
  const YAML::Node root = yaml::parseYaml(yaml_text, source);
  auto top = yaml::YamlSection::topLevel(root, source);

  SynthOptions o;
  {
    auto s = top.section("sequence");
    o.seed = s.get<std::uint64_t>("seed");
    o.frames = s.get<int>("frames");
    o.num_threads = s.get<int>("num_threads");
    s.rejectUnknown();
  }
  {
    auto s = top.section("sensor");
    auto& v = o.sensor;
    v.num_beams = s.get<int>("num_beams");
    v.elevation_max_deg = s.get<double>("elevation_max_deg");
    v.elevation_min_deg = s.get<double>("elevation_min_deg");
    v.azimuth_steps = s.get<int>("azimuth_steps");
    v.max_range = s.get<double>("max_range");
    v.min_range = s.get<double>("min_range");
    v.height = s.get<double>("height");
    v.rate_hz = s.get<double>("rate_hz");
    v.range_noise_sigma = s.get<double>("range_noise_sigma");
    v.dropout_probability = s.get<double>("dropout_probability");
    v.remission_noise_sigma = s.get<double>("remission_noise_sigma");
    s.rejectUnknown();
  }
  {
    auto s = top.section("ego");
    o.ego.speed = s.get<double>("speed");
    o.ego.lane_offset = s.get<double>("lane_offset");
    s.rejectUnknown();
  }
  {
    auto s = top.section("road");
    auto& v = o.road;
    v.lane_width = s.get<double>("lane_width");
    v.parking_width = s.get<double>("parking_width");
    v.sidewalk_width = s.get<double>("sidewalk_width");
    v.stretch_length = s.get<double>("stretch_length");
    v.parking_probability = s.get<double>("parking_probability");
    v.parking_lot_probability = s.get<double>("parking_lot_probability");
    v.parking_lot_depth = s.get<double>("parking_lot_depth");
    v.max_curvature = s.get<double>("max_curvature");
    v.curvature_wavelength = s.get<double>("curvature_wavelength");
    v.side_road_spacing = s.get<double>("side_road_spacing");
    v.side_road_length = s.get<double>("side_road_length");
    v.margin = s.get<double>("margin");
    v.ground_cell = s.get<double>("ground_cell");
    s.rejectUnknown();
  }
  {
    auto s = top.section("objects");
    auto& v = o.objects;
    v.building_probability = s.get<double>("building_probability");
    v.fence_probability = s.get<double>("fence_probability");
    v.trees_per_100m = s.get<double>("trees_per_100m");
    v.bushes_per_100m = s.get<double>("bushes_per_100m");
    v.poles_per_100m = s.get<double>("poles_per_100m");
    v.signs_per_100m = s.get<double>("signs_per_100m");
    v.parked_car_fill = s.get<double>("parked_car_fill");
    v.parked_bicycles_per_100m = s.get<double>("parked_bicycles_per_100m");
    v.parked_motorcycles_per_100m = s.get<double>("parked_motorcycles_per_100m");
    v.standing_persons_per_100m = s.get<double>("standing_persons_per_100m");
    v.moving_cars_per_100m = s.get<double>("moving_cars_per_100m");
    v.moving_trucks_per_100m = s.get<double>("moving_trucks_per_100m");
    v.moving_other_vehicles_per_100m = s.get<double>("moving_other_vehicles_per_100m");
    v.walking_persons_per_100m = s.get<double>("walking_persons_per_100m");
    v.bicyclists_per_100m = s.get<double>("bicyclists_per_100m");
    v.motorcyclists_per_100m = s.get<double>("motorcyclists_per_100m");
    v.parked_truck_share = s.get<double>("parked_truck_share");
    v.parked_other_vehicle_share = s.get<double>("parked_other_vehicle_share");
    s.rejectUnknown();
  }
  {
    auto s = top.section("calibration");
    o.calibration.velo_to_cam = read12(s, "Tr");
    for (const char* p : {"P0", "P1", "P2", "P3"}) o.calibration.projections[p] = read12(s, p);
    s.rejectUnknown();
  }
  o.remission_instance_spread = top.get<double>("remission_instance_spread");
  {
    // Keys are raw ids, not field names: a mapping checked entry by entry (an id twice is an error).
    const std::string where = top.where("remission");
    const auto table = top.get<YAML::Node>("remission");
    if (!table.IsMap()) throw Error(ErrorCode::kConfig, where, "missing or not a mapping");
    for (const auto& kv : table) {
      const std::string entry = where + "." + kv.first.Scalar();
      std::uint32_t raw = 0;
      double value = 0.0;
      try {
        raw = kv.first.as<std::uint32_t>();
        value = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw Error(ErrorCode::kConfig, entry, "needs 'raw id: remission'");
      }
      if (raw > 0xFFFF) throw Error(ErrorCode::kConfig, entry, "raw id outside 0..65535");
      if (!o.remission.emplace(raw, value).second) throw Error(ErrorCode::kConfig, entry, "duplicate raw id");
    }
  }
  top.rejectUnknown();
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
