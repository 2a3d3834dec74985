# pls4d synth: synthetic SemanticKITTI-layout sequences (libs/synth). Every key is required.
# Lengths in metres, angles in degrees, speeds in m/s. Densities are per 100 m of main road.
sequence:
  seed: 0                  # sequence i of a dataset uses seed + i
  frames: 100
  num_threads: 2           # ray-casting threads; results do not depend on it
sensor:                    # Velodyne HDL-64E as mounted on the KITTI car
  num_beams: 64
  elevation_max_deg: 2.0
  elevation_min_deg: -24.8
  azimuth_steps: 2048      # about 0.18 deg; gives 100k-130k returns per scan
  max_range: 80.0
  min_range: 2.5
  height: 1.73
  rate_hz: 10.0
  range_noise_sigma: 0.02
  dropout_probability: 0.02
  remission_noise_sigma: 0.03
ego:
  speed: 8.0
  lane_offset: -1.75       # right-hand lane
road:
  lane_width: 3.5
  parking_width: 2.5
  sidewalk_width: 3.0
  stretch_length: 40.0
  parking_probability: 0.5
  parking_lot_probability: 0.1
  parking_lot_depth: 14.0
  max_curvature: 0.015     # 1/m (radius 67 m at the tightest)
  curvature_wavelength: 150.0
  side_road_spacing: 120.0
  side_road_length: 60.0
  margin: 100.0
  ground_cell: 0.2
objects:
  building_probability: 0.6
  fence_probability: 0.5
  trees_per_100m: 40.0
  bushes_per_100m: 30.0
  poles_per_100m: 6.0
  signs_per_100m: 3.0
  parked_car_fill: 0.5
  parked_bicycles_per_100m: 1.5
  parked_motorcycles_per_100m: 0.8
  standing_persons_per_100m: 1.0
  moving_cars_per_100m: 2.0
  moving_trucks_per_100m: 0.3
  moving_other_vehicles_per_100m: 0.3
  walking_persons_per_100m: 3.0
  bicyclists_per_100m: 0.8
  motorcyclists_per_100m: 0.4
  parked_truck_share: 0.1
  parked_other_vehicle_share: 0.08
# Mean remission per raw SemanticKITTI id (config/semantic-kitti.yaml); each object varies
# uniformly by +-remission_instance_spread, each return by sensor.remission_noise_sigma.
remission_instance_spread: 0.1
remission:
  10: 0.30   # car (paint varies a lot per instance)
  11: 0.25   # bicycle
  15: 0.25   # motorcycle
  18: 0.30   # truck
  20: 0.30   # other-vehicle
  30: 0.28   # person
  31: 0.28   # bicyclist
  32: 0.28   # motorcyclist
  40: 0.22   # road (asphalt)
  44: 0.25   # parking
  48: 0.30   # sidewalk
  50: 0.26   # building
  51: 0.20   # fence
  60: 0.65   # lane-marking (paint)
  70: 0.45   # vegetation (high in near infrared)
  71: 0.30   # trunk
  72: 0.40   # terrain
  80: 0.32   # pole
  81: 0.80   # traffic-sign (retro-reflective)
  252: 0.30  # moving-car
  253: 0.28  # moving-bicyclist
  254: 0.28  # moving-person
  255: 0.28  # moving-motorcyclist
  258: 0.30  # moving-truck
  259: 0.30  # moving-other-vehicle
# calib.txt of the real KITTI sequence 00: Tr is velodyne to camera 0, P0..P3 the projections.
calibration:
  Tr: [4.276802385584e-04, -9.999672484946e-01, -8.084491683471e-03, -1.198459927713e-02,
       -7.210626507497e-03, 8.081198471645e-03, -9.999413164504e-01, -5.403984729748e-02,
       9.999738645903e-01, 4.859485810390e-04, -7.206933692422e-03, -2.921968648686e-01]
  P0: [7.188560000000e+02, 0.0, 6.071928000000e+02, 0.0,
       0.0, 7.188560000000e+02, 1.852157000000e+02, 0.0,
       0.0, 0.0, 1.0, 0.0]
  P1: [7.188560000000e+02, 0.0, 6.071928000000e+02, -3.861448000000e+02,
       0.0, 7.188560000000e+02, 1.852157000000e+02, 0.0,
       0.0, 0.0, 1.0, 0.0]
  P2: [7.188560000000e+02, 0.0, 6.071928000000e+02, 4.538225000000e+01,
       0.0, 7.188560000000e+02, 1.852157000000e+02, -1.130887000000e-01,
       0.0, 0.0, 1.0, 3.779761000000e-03]
  P3: [7.188560000000e+02, 0.0, 6.071928000000e+02, -3.372877000000e+02,
       0.0, 7.188560000000e+02, 1.852157000000e+02, 2.369057000000e+00,
       0.0, 0.0, 1.0, 4.915215000000e-03]
