#include "stlio/core/tracking_health.hpp"

#include <algorithm>
#include <cmath>

namespace stlio {

bool isFinite(const FilterState& s) {
  return std::isfinite(s.time) && s.rotation.allFinite() && s.position.allFinite() &&
         s.velocity.allFinite() && s.gyro_bias.allFinite() && s.accel_bias.allFinite() &&
         s.gravity.allFinite() && s.cov.allFinite();
}

void inflateForImuGap(FilterState& state, double gap, const HealthConfig& config) {
  if (!(gap > 0)) return;
  const double rot = config.gap_rotation_rate * gap;
  const double vel = config.gap_acceleration * gap;
  const double pos = 0.5 * config.gap_acceleration * gap * gap;
  for (int i = 0; i < 3; ++i) {
    state.cov(err::kRot + i, err::kRot + i) += rot * rot;
    state.cov(err::kVel + i, err::kVel + i) += vel * vel;
    state.cov(err::kPos + i, err::kPos + i) += pos * pos;
  }
}

FilterState resetToLastGood(const FilterState& last_good, double time, const HealthConfig& config) {
  FilterState s = last_good;
  const double elapsed = std::max(0.0, time - last_good.time);
  s.time = std::max(time, last_good.time);
  s.position += s.velocity * elapsed;
  inflateForImuGap(s, elapsed, config);
  constexpr double kMinVelocityVar = 1.0;  // (m/s)^2: the speed since is not known
  for (int i = 0; i < 3; ++i)
    s.cov(err::kVel + i, err::kVel + i) =
        std::max(s.cov(err::kVel + i, err::kVel + i), kMinVelocityVar);
  return s;
}

TrackingHealth::Report TrackingHealth::assess(const Scan& scan) {
  Report report;
  const auto degrade = [&](const std::string& why) {
    if (report.verdict == Verdict::kTracking) report.verdict = Verdict::kDegraded;
    report.message += (report.message.empty() ? "" : "; ") + why;
  };
  if (!has_update_) {  // the first scan anchors the map: nothing to register against yet
    has_update_ = true;
    last_update_ = scan.end_time;
  }
  if (scan.updated) last_update_ = scan.end_time;
  if (scan.was_reset)
    degrade("the filter state was not finite: reset to the last good pose, velocity unknown");
  if (scan.imu_gap > config_.max_imu_gap)
    degrade("IMU gap of " + std::to_string(scan.imu_gap) + " s (max_imu_gap " +
            std::to_string(config_.max_imu_gap) + "): motion covariance widened");
  if (has_previous_) {
    const double scan_gap = scan.start_time - previous_end_;
    if (scan_gap > config_.max_scan_gap)
      degrade("no scan for " + std::to_string(scan_gap) + " s (max_scan_gap " +
              std::to_string(config_.max_scan_gap) + "): scans missing");
  }
  has_previous_ = true;
  previous_end_ = std::max(previous_end_, scan.end_time);
  const double unregistered = scan.end_time - last_update_;
  if (!scan.updated && unregistered > config_.lost_after) {
    report.verdict = Verdict::kLost;
    report.message += std::string(report.message.empty() ? "" : "; ") + "IMU-only poses for " +
                      std::to_string(unregistered) + " s (lost_after " +
                      std::to_string(config_.lost_after) + "): lost until a scan registers";
  }
  return report;
}

}  // namespace stlio
