#pragma once
// Plain mirrors of stlio's own topics (idl/stlio_msgs.idl), free of the generated C types.
#include <cstdint>
#include <string>
#include <vector>

#include "stlio/core/static_map.hpp"
#include "stlio/io/messages.hpp"

namespace stlio::dds {

struct ScanFacts {
  double pose_time = 0;
  double propagate_ms = 0, undistort_ms = 0, downsample_ms = 0, stability_ms = 0,
         registration_ms = 0, map_update_ms = 0, mapping_ms = 0, total_ms = 0;
  double decode_ms = 0, latency_ms = 0;
  uint32_t downsampled_points = 0, matched_points = 0, iterations = 0;
  double degeneracy_rotation = 0, degeneracy_position = 0;
  double condition_rotation = 0, condition_position = 0;
  uint32_t stable = 0, unstable = 0, unreliable = 0, searches = 0, fits = 0;
  uint32_t clusters = 0, dynamic_clusters = 0, false_positive_clusters = 0, small_clusters = 0,
           outlier_clusters = 0, noise_points = 0, grown_points = 0, long_term_points = 0;
  uint64_t map_points = 0;
  std::string message;
};

// The Livox CustomMsg under its two ROS 2 names (one layout): the type decides which DDS type a
// topic carries. livox_ros_driver2 (Mid-360, HAP) and livox_ros2_driver's livox_interfaces
// (Avia, Horizon, Mid-40).
struct LivoxDriver2Message : io::LivoxCustomMessage {};
struct LivoxInterfacesMessage : io::LivoxCustomMessage {};

enum class TrackingState : uint8_t { kInitialising = 0, kTracking = 1, kDegraded = 2, kLost = 3 };

struct ScanLabelsMessage {
  io::Header header;        // the input scan's header
  uint64_t scan_index = 0;  // input scans accepted before this one: gaps are dropped scans
  TrackingState state = TrackingState::kInitialising;
  bool has_pose = false;
  std::vector<uint8_t> labels;
  ScanFacts facts;
};

struct MapDeltaMessage {
  io::Header header;
  MapDelta delta;
};

struct MapSnapshotMessage {
  io::Header header;
  MapSnapshot snapshot;
};

struct StageLatency {
  std::string stage;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

struct QueueDepth {
  std::string queue;
  uint32_t depth = 0, capacity = 0;
};

struct InputIssueCount {
  std::string issue;  // daemon/README.md, "Input checks"
  uint64_t count = 0;
};

struct MemoryUse {
  std::string component;  // daemon/README.md, "Status"
  uint64_t bytes = 0;
};

struct StatusMessage {
  io::Header header;
  std::string state;
  std::string message;
  double uptime_s = 0;
  double imu_rate_hz = 0, points_rate_hz = 0, odometry_rate_hz = 0;
  uint64_t imu_received = 0, scans_received = 0, scans_processed = 0, scans_dropped = 0,
           scans_rejected = 0, imu_rejected = 0, queue_overflows = 0;
  std::vector<StageLatency> latency;
  std::vector<QueueDepth> queues;
  double condition_rotation = 0, condition_position = 0;
  uint64_t map_version = 0, map_points = 0;
  std::vector<InputIssueCount> input_issues;  // kinds seen so far, totals since start
  std::vector<MemoryUse> memory;
};

}  // namespace stlio::dds
