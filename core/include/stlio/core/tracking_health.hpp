#pragma once
// How far the estimator can be trusted, scan by scan: gaps in the IMU or in the scans make a pose
// DEGRADED; poses from the IMU alone (no registration update) for longer than `lost_after` make
// it LOST. Across an IMU gap the filter's covariance is widened by the motion the IMU did not see,
// so that the registration of the next scan can pull the pose back. A state that is no longer
// finite (an IMU sample of absurd magnitude) is reset to the last good one: a NaN pose is never
// reported, and the maps are kept.
#include <string>

#include "stlio/core/filter_state.hpp"

namespace stlio {

struct HealthConfig {
  double max_imu_gap = 0.1;    // s between IMU samples; longer: the scan's pose is DEGRADED
  double max_scan_gap = 0.25;  // s from a scan's end to the next one's start; longer: DEGRADED
  double lost_after = 1.0;     // s of IMU-only poses after which the state is LOST
  // Motion assumed unseen across an IMU gap of dt s: rotation sigma rate * dt, velocity sigma
  // acceleration * dt, position sigma acceleration * dt^2 / 2.
  double gap_rotation_rate = 0.2;  // rad/s
  double gap_acceleration = 1.0;   // m/s^2
};

// Every component of the state and its covariance is finite.
bool isFinite(const FilterState& state);

// Widens the covariance for an IMU gap of `gap` s (see HealthConfig).
void inflateForImuGap(FilterState& state, double gap, const HealthConfig& config);

// The last good state carried to `time` at its velocity (the IMU since is not trusted), with the
// covariance of an IMU gap from the last good time to `time` and a velocity sigma of at least
// 1 m/s.
FilterState resetToLastGood(const FilterState& last_good, double time, const HealthConfig& config);

// Decides one scan's health from what happened to it.
class TrackingHealth {
 public:
  explicit TrackingHealth(const HealthConfig& config) : config_(config) {}

  struct Scan {
    double start_time = 0, end_time = 0;
    double imu_gap = 0;      // longest IMU sample interval the propagation crossed, s
    bool updated = false;    // the registration updated the state
    bool was_reset = false;  // the state was reset to the last good one (non-finite)
  };
  enum class Verdict { kTracking, kDegraded, kLost };
  struct Report {
    Verdict verdict = Verdict::kTracking;
    std::string message;  // why, empty when tracking
  };
  // Call once per processed scan, in order, after its registration.
  Report assess(const Scan& scan);

 private:
  HealthConfig config_;
  bool has_previous_ = false;
  double previous_end_ = 0;
  double last_update_ = 0;  // end time of the last scan whose registration updated the state
  bool has_update_ = false;
};

}  // namespace stlio
