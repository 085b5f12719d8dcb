#pragma once
// stlio-record's work: the daemon's outputs from DDS into the offline runner's output folder
// (DESIGN.md), so that stlio-eval reads either. It also takes the input clouds (the labels'
// x, y, z come from them) and writes a scan's files once its labels, odometry and map delta are
// all in; the folder is committed when the daemon reports "stopping", on SIGINT / SIGTERM, or
// after `idle_timeout` seconds without a message.
#include <cstdint>
#include <ostream>
#include <string>

namespace stlio::record {

struct RecordOptions {
  std::string out_dir;
  std::string config_path;  // sensor YAML: frame ids and the config in summary.json (optional)
  uint32_t domain = 0;
  std::string points_topic = "rt/points";
  std::string points_type = "pointcloud2";  // or livox_ros_driver2, livox_interfaces
  std::string labels_topic = "rt/stlio/labels";
  std::string odometry_topic = "rt/stlio/odometry";
  std::string map_delta_topic = "rt/stlio/map_delta";
  std::string map_snapshot_topic = "rt/stlio/map_snapshot";
  std::string status_topic = "rt/stlio/status";
  double idle_timeout = 0;  // s; 0: wait for the daemon's "stopping" or a signal
  std::string stats_path;   // JSON of the daemon's figures seen live (latency, drops); optional
  bool mcap = false;        // also DIR/outputs.mcap: the same topics as a ROS 2 bag
  std::ostream* log = nullptr;
};

struct RecordCounts {
  uint64_t scans = 0, odometry = 0, deltas = 0, snapshots = 0, inputs_missing = 0;
  uint64_t gaps = 0;  // scans the daemon dropped (the jumps of scan_index, summed)
  bool map_synchronised = false;
  uint64_t daemon_dropped = 0, daemon_rejected = 0;  // from the daemon's last status
  double latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;  // arrival -> odometry
  double odometry_max_gap_s = 0;  // largest step between consecutive odometry stamps
};

RecordCounts record(const RecordOptions& options);  // throws std::runtime_error

}  // namespace stlio::record
