# stliod's default configuration. Every key is documented in daemon/README.md; absent keys keep
# their defaults. Relative paths are resolved against this file's folder.
sensor: sensors/vlp16.yaml      # the sensor YAML (same file and keys as stlio-run's --config)
dds:
  domain: 0                     # ROS_DOMAIN_ID
  input_reliability: best_effort  # what ROS 2 drivers publish; reliable for a lossless replay
  input_depth: 5
  points_type: pointcloud2       # or livox_ros_driver2, livox_interfaces (Livox CustomMsg)
  topics:
    imu: rt/imu
    points: rt/points
    odometry: rt/stlio/odometry
    labels: rt/stlio/labels
    map_delta: rt/stlio/map_delta
    map_snapshot: rt/stlio/map_snapshot
    status: rt/stlio/status
queues:
  imu: 8192
  clouds: 4
  scans: 4
  outputs: 64
max_lag: 0.5                    # s behind the input before scans are dropped (drop newest)
status_period: 1.0
snapshot_period: 30.0           # s between map snapshots while a snapshot reader is matched (and one for each that joins);
                                # the map's copy for them is dropped this long after the last one left
delta_history: 200
# memory_release_period: 60     # s of scan time between hand-backs of free memory to the kernel
                                # (default: the allocator's; daemon/README.md)
state_dir: ""                   # empty: no state files (the systemd unit passes --state-dir)
