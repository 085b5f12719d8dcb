#pragma once
// What one run did, for DIR/summary.json (and the closing line on stderr). summary.json is the
// one output besides timing.csv that carries wall-clock figures (per-scan ms, wall time).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "stlio/core/lio.hpp"
#include "stlio/run/run_config.hpp"
#include "stlio/run/topic_selection.hpp"

namespace stlio::run {

struct StageSamples {  // per processed scan, ms
  std::vector<double> propagate, undistort, downsample, stability, registration, map_update,
      mapping, labels, scc_map, static_map, total;
  void add(const StageTimes& t);
};

// The static map at the end of the run, and whether the deltas alone rebuilt it exactly.
struct StaticMapSummary {
  bool written = false;             // static_map.pcd
  uint64_t points = 0;              // in the saved map
  uint64_t version = 0;             // of the saved map (one per scan with a pose)
  uint64_t deltas = 0;              // deltas applied to the replica
  uint64_t added_points = 0;        // over all deltas
  uint64_t removed_regions = 0;     // over all deltas
  uint64_t refused_points = 0;      // at the map's cap
  uint64_t crowded_points = 0;      // kept out by static_map.min_spacing (their cell was free)
  uint64_t full_region_points = 0;  // offered to a full region's free cells (full_after)
  bool replica_identical = false;   // the map rebuilt from the deltas equals the saved one
};

struct RunSummary {
  std::string bag;
  std::string config_path;
  std::string input_kind = "bag";  // or "benchmark_frames" (a folder of pcd/ frames)
  std::string poses_file;          // --poses: the given poses replaced the estimator
  RunConfig config;
  SelectedTopics topics;
  uint64_t scans_in = 0;         // point-cloud messages read
  uint64_t scans_processed = 0;  // results from the estimator
  uint64_t scans_with_pose = 0;
  uint64_t scans_without_pose = 0;
  uint64_t decode_errors = 0;   // clouds that could not be decoded (all points FILTERED)
  uint64_t scans_rejected = 0;  // clouds the input checks refused, decode errors included
  uint64_t imu_rejected = 0;    // IMU samples the input checks refused
  // The input checks' findings by kind (input_checks.hpp), the kinds seen, in enum order.
  std::vector<std::pair<std::string, uint64_t>> input_issues;
  uint64_t label_count_mismatches = 0;  // results whose labels did not match the point count
  uint64_t imu_samples = 0;
  AccelUnitCheck accel_check;
  StageSamples stages;
  double wall_seconds = 0;
  LioState final_state = LioState::kInitialising;
  std::array<uint64_t, 4>
      state_counts{};        // processed scans: initialising, tracking, degraded, lost
  std::string last_message;  // the estimator's last non-empty ScanResult::message
  std::array<uint64_t, 4> label_counts{};  // STATIC, DYNAMIC, UNRELIABLE, FILTERED
  StaticMapSummary static_map;
  // At the end of the run, bytes (estimates from capacities; deterministic): the estimator's maps
  // and the replica the runner rebuilds from the deltas (as a consumer of stliod would).
  LioMemory memory;
  uint64_t replica_memory = 0;
  std::vector<std::string> warnings;
  std::string error;  // why the run failed (empty: success)
};

// Nearest-rank percentile (p in [0, 100]) of unsorted values; 0 for none.
double percentile(std::vector<double> values, double p);

// Pretty-printed JSON, keys in a fixed order.
std::string summaryJson(const RunSummary& summary);

}  // namespace stlio::run
