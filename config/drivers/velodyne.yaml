# stliod for Velodyne (velodyne_driver + velodyne_pointcloud): clouds on /velodyne_points with a
# per-point float32 time; the IMU is your own (here /imu/data), in m/s^2.
# The topic names are the driver's defaults: check them with `ros2 topic list` (a ROS topic /x is
# the DDS topic rt/x) and set the extrinsic in the sensor YAML (docs/first-run.md).
sensor: ../sensors/vlp16.yaml
dds:
  domain: 0                     # your ROS_DOMAIN_ID
  input_reliability: best_effort
  points_type: pointcloud2
  topics:
    imu: rt/imu/data
    points: rt/velodyne_points
state_dir: ""                   # the systemd unit passes --state-dir /var/lib/stlio
