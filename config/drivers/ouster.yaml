# stliod for Ouster (ouster-ros): organised clouds on /ouster/points with a per-point uint32 t (ns), the
# built-in IMU on /ouster/imu in m/s^2. Use os1-128.yaml for a 128-beam unit.
# The topic names are the driver's defaults: check them with `ros2 topic list` (a ROS topic /x is
# the DDS topic rt/x) and set the extrinsic in the sensor YAML (docs/first-run.md).
sensor: ../sensors/os1-64.yaml
dds:
  domain: 0                     # your ROS_DOMAIN_ID
  input_reliability: best_effort
  points_type: pointcloud2
  topics:
    imu: rt/ouster/imu
    points: rt/ouster/points
state_dir: ""                   # the systemd unit passes --state-dir /var/lib/stlio
