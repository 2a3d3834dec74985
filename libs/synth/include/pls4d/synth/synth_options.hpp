#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>

namespace pls4d::synth {

// HDL-64E-like spinning LiDAR. Beams are spaced evenly in elevation (the real sensor's spacing
// is slightly uneven); one return per ray.
struct SensorOptions {
  int num_beams = 64;
  double elevation_max_deg = 2.0;
  double elevation_min_deg = -24.8;
  int azimuth_steps = 2048;           // rays per beam and revolution
  double max_range = 80.0;            // m; farther surfaces give no return
  double min_range = 2.5;             // m; nearer returns are dropped (ego body, as on KITTI)
  double height = 1.73;               // m above the ground
  double rate_hz = 10.0;              // scans per second
  double range_noise_sigma = 0.02;    // m, Gaussian along the ray
  double dropout_probability = 0.02;  // per ray, independent of everything else
  double remission_noise_sigma = 0.03;
};

// The ego vehicle drives the main road at constant speed in the right-hand lane.
struct EgoOptions {
  double speed = 8.0;         // m/s
  double lane_offset = -1.75; // m, lateral offset from the centre line (negative = right)
};

// Main road: two lanes with curves (curvature is a sum of random sinusoids), optional parking
// strips, sidewalks, side streets and parking lots; everything else is terrain.
struct RoadOptions {
  double lane_width = 3.5;          // m; the road spans +-lane_width around the centre line
  double parking_width = 2.5;       // m, parking strip beside the road where present
  double sidewalk_width = 3.0;      // m
  double stretch_length = 40.0;     // m; layout (parking, buildings, lots) changes per stretch
  double parking_probability = 0.5; // per stretch and side
  double parking_lot_probability = 0.15;  // per stretch and side: a lot behind the sidewalk
  double parking_lot_depth = 14.0;  // m
  double max_curvature = 0.015;     // 1/m
  double curvature_wavelength = 150.0;  // m
  double side_road_spacing = 120.0; // m, mean distance between side streets
  double side_road_length = 60.0;   // m
  double margin = 100.0;            // m of road before the start and after the end of the drive
  double ground_cell = 0.2;         // m, resolution of the ground class raster
};

// Object densities per 100 m of main road (both sides together) and sizes.
struct ObjectOptions {
  double building_probability = 0.6;  // per stretch and side
  double fence_probability = 0.4;     // per stretch and side without a building
  double trees_per_100m = 10.0;
  double bushes_per_100m = 8.0;
  double poles_per_100m = 6.0;
  double signs_per_100m = 3.0;
  double parked_car_fill = 0.7;       // share of parking slots taken
  double parked_bicycles_per_100m = 1.5;
  double parked_motorcycles_per_100m = 0.8;
  double standing_persons_per_100m = 1.0;
  double moving_cars_per_100m = 2.0;  // same and opposite direction
  double moving_trucks_per_100m = 0.3;
  double moving_other_vehicles_per_100m = 0.3;
  double walking_persons_per_100m = 3.0;
  double bicyclists_per_100m = 0.8;
  double motorcyclists_per_100m = 0.4;
  double parked_truck_share = 0.1;    // of parked vehicles
  double parked_other_vehicle_share = 0.08;
};

// Calibration written to calib.txt; defaults are the real KITTI values of sequence 00.
struct CalibrationOptions {
  std::array<double, 12> velo_to_cam{};  // Tr, 3x4 row-major
  std::map<std::string, std::array<double, 12>> projections;  // P0..P3
};

struct SynthOptions {
  std::uint64_t seed = 0;     // sequence i of a dataset uses seed + i
  int frames = 100;
  int num_threads = 2;        // ray-casting threads; the output does not depend on it
  SensorOptions sensor;
  EgoOptions ego;
  RoadOptions road;
  ObjectOptions objects;
  CalibrationOptions calibration;
  // Mean remission per raw semantic id (material); objects vary around it per instance.
  std::map<std::uint32_t, double> remission;
  double remission_instance_spread = 0.1;  // +- uniform per object
};

// Reads a synth YAML file. Every key must be present and known; throws pls4d::Error (kIo,
// kConfig) naming the file and the field.
SynthOptions loadSynthOptions(const std::string& path);
SynthOptions parseSynthOptions(const std::string& yaml_text, const std::string& source);
// config/synth.yaml from defaultConfigDir().
SynthOptions loadDefaultSynthOptions();
// Throws kInvalidArgument naming the field when a value is outside its range.
void validate(const SynthOptions& options, const std::string& source = "SynthOptions");

}  // namespace pls4d::synth
