# stliod for Livox Mid-360 / HAP (livox_ros_driver2, xfer_format 1 = CustomMsg): /livox/lidar and the
# built-in IMU on /livox/imu in g. With xfer_format 0 (PointCloud2) set points_type:
# pointcloud2.
# The topic names are the driver's defaults: check them with `ros2 topic list` (a ROS topic /x is
# the DDS topic rt/x) and set the extrinsic in the sensor YAML (docs/first-run.md).
sensor: ../sensors/mid360.yaml
dds:
  domain: 0                     # your ROS_DOMAIN_ID
  input_reliability: best_effort
  points_type: livox_ros_driver2
  topics:
    imu: rt/livox/imu
    points: rt/livox/lidar
state_dir: ""                   # the systemd unit passes --state-dir /var/lib/stlio
