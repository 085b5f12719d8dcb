#pragma once
// The per-scan output files of a run: outputs.bag (/stlio/labels, /stlio/odometry),
// trajectory.tum and timing.csv, all written to the folder's .part names. Input scans are queued
// in arrival order with their label clouds; each estimator result labels the oldest one, and a
// scan that failed to decode is written as it is (all FILTERED) when its turn comes, so every
// input scan gets exactly one labels message, in input order.
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "stlio/core/lio.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/output_folder.hpp"
#include "stlio/run/run_summary.hpp"
#include "stlio/run/timing_csv.hpp"

namespace stlio::run {

inline constexpr const char* kLabelsTopic = "/stlio/labels";
inline constexpr const char* kOdometryTopic = "/stlio/odometry";

// static_map.pcd: the map's points (binary PCD, intensity 0), in the snapshot's order.
void writeMapPcd(const std::string& path, const MapSnapshot& map);

class ScanOutputs {
 public:
  // Counters and label counts go to `summary`, which must outlive this object.
  ScanOutputs(OutputFolder& folder, const OutputConfig& frames, RunSummary& summary);

  // An input scan, in arrival order: `decoded` false when the estimator will never see it.
  void addInput(io::PointCloud2Message label_cloud, bool decoded);
  // The estimator's result for the oldest decoded input scan. `odometry`: the message to write
  // instead of one made from the result (the DDS recorder passes the one it received, so that
  // its files match the runner's bit for bit; a quaternion does not survive a rotation matrix).
  void addResult(const ScanResult& result, const io::OdometryMessage* odometry = nullptr);
  // Writes what is still queued (no result will come) and closes the files (still .part).
  void finish();
  // Writes static_map.pcd (.part) from the estimator's final map and compares it with the map
  // rebuilt from the results' deltas alone (summary.static_map.replica_identical).
  void writeStaticMap(const StaticMap& map);
  // The same from a map held elsewhere (the DDS recorder's, rebuilt from snapshot and deltas).
  void writeStaticMap(const MapSnapshot& saved, size_t refused_points);
  // A subscriber that joined late (the DDS recorder): the deltas check starts from this map, and
  // the results' deltas it already holds (versions up to its own) are skipped.
  void startReplicaFrom(const MapSnapshot& snapshot);
  // Set when a result could not be paired with an input scan by stamp (a core bug).
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  struct Pending {
    io::PointCloud2Message cloud;
    bool decoded = false;
  };
  void writeLabels(const io::PointCloud2Message& cloud);
  void writeUnprocessed(const Pending& pending);
  void flushUndecodedFront();
  void applyDelta(const MapDelta& delta);

  OutputConfig frames_;
  RunSummary& summary_;
  std::deque<Pending> pending_;
  io::BagWriter bag_;
  TimingCsv timing_;
  std::string trajectory_path_;
  std::string map_path_;
  StaticMapReplica replica_;  // what a consumer of the deltas holds
  bool replica_broken_ = false;
  bool replica_seeded_ = false;  // startReplicaFrom() was called
  std::vector<io::StampedPose> poses_;
  std::vector<std::string> problems_;
};

}  // namespace stlio::run
