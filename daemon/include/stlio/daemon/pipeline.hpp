#pragma once
// stliod's per-scan path: four stages on their own threads, joined by bounded lock-free
// single-producer / single-consumer queues (moodycamel::ReaderWriterQueue); no mutex anywhere.
//
//   pushImu (IMU reader's callback) ───────────────────────────┐
//   pushCloud (cloud reader's callback) → [clouds] → decode → [scans] → estimate → [outputs] →
//   publish
//
// [outputs] carries two things per scan, in order: its pose as soon as the estimator has it
// (published as odometry at once), then everything else (labels, map delta) once the map update
// and the map-building stage are done.
//
// IMU is never dropped: its queue holds many seconds and the estimator takes it before anything
// else. When the estimator falls behind, whole scans are dropped by one policy, "drop newest":
// a scan that arrives while the estimator lags more than `max_lag` seconds of sensor time behind
// (the oldest scan it holds, waiting for IMU or for its turn) is dropped and counted (the
// scan_index of the labels shows the gap). Every accepted scan gets exactly one output, in input
// order: undecodable ones too (all FILTERED, with the reason). stop() drains every queue.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "stlio/core/lio.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/messages.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/run/run_config.hpp"

namespace stlio::daemon {

using SteadyTime = std::chrono::steady_clock::time_point;

struct PipelineConfig {
  LioConfig lio;
  io::CloudDecodeOptions decode;
  AccelUnit accel_unit = AccelUnit::kMetersPerSecondSquared;
  run::InputLimits limits;  // the input checks (input_checks.hpp)
  // Receives the input checks' rate-limited lines (from the IMU callback's and the decoder's
  // threads); empty: not logged, only counted.
  std::function<void(const std::string&)> log;
  // Queue capacities are lower bounds: moodycamel rounds each up (to 2^k - 1).
  size_t imu_queue = 8192;   // IMU samples (40 s at 200 Hz): never expected to fill
  size_t cloud_queue = 4;    // raw clouds waiting for the decoder
  size_t scan_queue = 4;     // decoded scans handed to the estimator
  size_t output_queue = 64;  // results waiting for the publisher
  // The drop point: s (sensor time) the estimator may lag behind the input, from the oldest scan
  // it holds to the newest arrival. Until the first pose the IMU initialisation window is added:
  // the scans of that window wait for it, then go through back to back.
  double max_lag = 0.5;
  double status_period = 1.0;  // s between status reports
};

// A scan's pose, handed to the sink as soon as the estimator has it (Lio::PoseReady): before the
// map update and the map-building stage, whose results follow in the scan's ScanOutput. The
// odometry goes out without waiting for them.
struct PoseOutput {
  io::Header header;   // the input's
  SteadyTime arrival;  // when the cloud's callback took it
  ScanResult partial;  // pose fields only (see Lio::PoseReady); labels left empty
};

// What became of one accepted input scan, handed to the sink in input order.
struct ScanOutput {
  io::Header header;        // the input's
  uint64_t scan_index = 0;  // accepted scans before this one (dropped ones included)
  uint32_t input_points = 0;
  bool decoded = true;               // false: decode_error says why; no result comes
  std::optional<ScanResult> result;  // empty when not decoded (or never answered)
  std::string decode_error;
  double decode_ms = 0;
  SteadyTime arrival;  // when the cloud's callback took it
  // Set by the pipeline: the sink's onPose() had this scan's pose, this long after arrival.
  bool pose_sent = false;
  double pose_latency_ms = 0;
};

// A copy of the whole static map (StaticMap::unorderedCopy) at its version then, handed to the
// sink in order with the scans: it holds the deltas of every ScanOutput before it, and possibly
// of some after it (their versions are at most its own).
struct MapCopy {
  MapSnapshot map;
  bool final = false;  // the estimator's last word: the map as the run ends
};

// Called on the publish thread only, in scan order: a scan's onPose() (when it has a pose)
// before its onScan(); onMapCopy() when asked for, and once at the end (final).
class ScanSink {
 public:
  virtual ~ScanSink() = default;
  virtual void onPose(const PoseOutput& /*pose*/, SteadyTime /*now*/) {}
  virtual void onScan(const ScanOutput& output, SteadyTime now) = 0;
  virtual void onStatus(const dds::StatusMessage& status) = 0;
  virtual void onMapCopy(MapCopy&& /*copy*/) {}
  // The exception: read by the estimator's thread (so thread-safe), after each scan and while
  // it idles (at least every 0.1 s). A sink raises it to ask for a copy of the map: each new
  // value gets one onMapCopy(), of the map as the estimator has it then.
  virtual uint64_t mapCopyRequests() const { return 0; }
};

class Pipeline {
 public:
  Pipeline(const PipelineConfig& config, ScanSink& sink);
  ~Pipeline();  // stop()
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Each called from one thread only (the reader's callback), never blocking; the clouds come
  // either as PointCloud2 or as Livox CustomMsg, not both.
  void pushImu(io::ImuMessage&& imu);
  void pushCloud(io::PointCloud2Message&& cloud);
  void pushLivox(io::LivoxCustomMessage&& cloud);

  // Stops taking input, processes and publishes everything accepted, joins the threads. Call it
  // once the producers have stopped (stliod deletes its DDS readers first): a push racing with
  // stop() may be counted as received and never come out.
  void stop();
  // Safe to change while running (SIGHUP).
  void setStatusPeriod(double seconds);
  void setMaxLag(double seconds);

  struct Counters {
    uint64_t imu_received = 0, imu_rejected = 0, imu_overflows = 0;
    uint64_t scans_received = 0, scans_dropped = 0, scans_rejected = 0, scans_published = 0;
    // Memory: the process's resident set and the bytes it holds from malloc now; the estimator's
    // maps' heap as last sampled (once a status period, Lio::memory()).
    uint64_t process_rss_bytes = 0, heap_in_use_bytes = 0, long_term_map_bytes = 0,
             temporal_window_bytes = 0, static_map_bytes = 0;
  };
  Counters counters() const;
  // Seconds since each stage thread last came round its loop (the watchdog's health check).
  double stalestStageSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio::daemon
