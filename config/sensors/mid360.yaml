# Livox Mid-360: 360 x (-7..52) deg non-repetitive, 200 k points/s, 10 Hz; livox_ros_driver2
# publishes CustomMsg (offset_time per point, ns from timebase) or PointCloud2 on /livox/lidar and
# the built-in IMU, in g, on /livox/imu.
# Values match stlio-sim's `mid360` model, so simulated recordings run as they are. Every key is
# documented in config/sensors/README.md; keys left out take the defaults listed there.
name: mid360
description: Livox Mid-360, handheld or robot
input:
  imu_topic: ""       # empty: the bag's only sensor_msgs/Imu topic (driver default: /livox/imu)
  points_topic: ""    # empty: the bag's only point-cloud topic (driver default: /livox/lidar)
  time_convention: auto  # CustomMsg always uses offset_time; PointCloud2: offset_time or timestamp
  stamp_position: start
  imu_accel_unit: g
  sweep_period: 0.1   # s; used by time_convention azimuth only
  rotation: clockwise # used by time_convention azimuth only
output:
  odom_frame: odom
  child_frame: base_link
extrinsic:            # LiDAR pose in the IMU (body) frame
  translation: [0.04165, 0.02326, -0.0284]
  rpy_deg: [0.0, 0.0, 0.0]
preprocess:
  min_range: 0.5
  max_range: 40.0
  downsample_voxel: 0.3
lidar_noise:
  range_sigma: 0.02
  bearing_sigma_deg: 0.1
imu_noise:
  gyro_noise: 1.0e-3
  accel_noise: 1.0e-2
  gyro_bias_walk: 1.0e-4
  accel_bias_walk: 1.0e-3
imu_init:
  window: 1.0
  max_gyro_std: 0.02
  max_accel_std: 0.15
registration:
  max_iterations: 5
  convergence_rotation: 1.0e-4
  convergence_translation: 1.0e-3
  min_matches: 20
map:
  voxel_size: 1.0
  max_layer: 3
  min_points_to_fit: 5
  planarity_threshold: 0.0025
  max_points_per_plane: 1000
  max_voxels: 50000
  sigma_gate: 3.0
  confirm_scans: 10     # a leaf fed by fewer scans is unconfirmed ...
  forget_after: 100     # ... and dropped after this many scans without a point
dynamic:
  consensus_share: 0.2   # in-scan consensus; the Avia keeps 0.25 (config/sensors/README.md)
