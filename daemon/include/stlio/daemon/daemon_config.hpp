#pragma once
// stliod's configuration (config/stliod.yaml, documented in daemon/README.md): the sensor YAML
// of the offline runner (same file, same keys) plus the DDS side, the pipeline's queues and the
// state folder. Parsed strictly: unknown keys and bad values are errors naming the key path.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "stlio/dds/points_endpoints.hpp"
#include "stlio/run/run_config.hpp"

namespace stlio::daemon {

struct Topics {
  std::string imu = "rt/imu";
  std::string points = "rt/points";
  std::string odometry = "rt/stlio/odometry";
  std::string labels = "rt/stlio/labels";
  std::string map_delta = "rt/stlio/map_delta";
  std::string map_snapshot = "rt/stlio/map_snapshot";
  std::string status = "rt/stlio/status";
};

struct DdsConfig {
  uint32_t domain = 0;          // ROS_DOMAIN_ID
  bool input_reliable = false;  // false: BEST_EFFORT, what ROS drivers publish (matches both)
  int input_depth = 5;          // KEEP_LAST depth of the input readers' histories
  dds::PointsType points_type = dds::PointsType::kPointCloud2;  // the points topic's type
  Topics topics;
};

struct QueueConfig {
  int imu = 8192;    // IMU samples
  int clouds = 4;    // raw clouds waiting for the decoder
  int scans = 4;     // decoded scans handed to the estimator
  int outputs = 64;  // results waiting for the publisher
};

struct DaemonConfig {
  double max_lag = 0.5;     // s the estimator may lag behind the input before scans are dropped
  std::string sensor_path;  // the sensor YAML, resolved against the daemon config's folder
  run::RunConfig sensor;
  DdsConfig dds;
  QueueConfig queues;
  double status_period = 1.0;     // s between status messages
  double snapshot_period = 30.0;  // s between static-map snapshots while a reader listens
  int delta_history = 200;        // map deltas kept for late joiners (TRANSIENT_LOCAL)
  // s of scan time between hand-backs of the allocator's free pages to the kernel; 0: only after
  // a snapshot or the copy's drop. Unset: the allocator's own (process_memory.hpp).
  std::optional<double> memory_release_period;
  std::string state_dir;  // where SIGTERM writes static_map.pcd and trajectory.tum
};

// `origin` names the text in messages and resolves a relative sensor path; `load_sensor` reads
// the sensor YAML it names (a fuzzer gives its own: it must not open files of its choosing).
// Throws ConfigError.
using SensorLoader = std::function<run::RunConfig(const std::string& path)>;
DaemonConfig parseDaemonConfig(const std::string& yaml_text, const std::string& origin,
                               const SensorLoader& load_sensor = run::loadRunConfig);
DaemonConfig loadDaemonConfig(const std::string& path);

}  // namespace stlio::daemon
