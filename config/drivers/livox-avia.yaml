# stliod for Livox Avia / Horizon / Mid-40 (livox_ros2_driver, CustomMsg =
# livox_interfaces/msg/CustomMsg): /livox/lidar and the built-in IMU on /livox/imu in g.
# The topic names are the driver's defaults: check them with `ros2 topic list` (a ROS topic /x is
# the DDS topic rt/x) and set the extrinsic in the sensor YAML (docs/first-run.md).
sensor: ../sensors/avia.yaml
dds:
  domain: 0                     # your ROS_DOMAIN_ID
  input_reliability: best_effort
  points_type: livox_interfaces
  topics:
    imu: rt/livox/imu
    points: rt/livox/lidar
state_dir: ""                   # the systemd unit passes --state-dir /var/lib/stlio
