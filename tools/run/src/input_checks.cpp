#include "stlio/run/input_checks.hpp"

#include <cmath>

#include "stlio/io/imu_convert.hpp"
#include "stlio/run/odometry_output.hpp"  // secondsToNs

namespace stlio::run {

const char* toString(InputIssue issue) {
  switch (issue) {
    case InputIssue::kCloudMalformed:
      return "cloud_malformed";
    case InputIssue::kCloudTooLarge:
      return "cloud_too_large";
    case InputIssue::kCloudStampRepeated:
      return "cloud_stamp_repeated";
    case InputIssue::kCloudStampBackwards:
      return "cloud_stamp_backwards";
    case InputIssue::kCloudStampJump:
      return "cloud_stamp_jump";
    case InputIssue::kCloudAheadOfImu:
      return "cloud_ahead_of_imu";
    case InputIssue::kCloudBehindImu:
      return "cloud_behind_imu";
    case InputIssue::kCloudEmpty:
      return "cloud_empty";
    case InputIssue::kCloudNonFinite:
      return "cloud_non_finite_points";
    case InputIssue::kImuNonFinite:
      return "imu_non_finite";
    case InputIssue::kImuStampRepeated:
      return "imu_stamp_repeated";
    case InputIssue::kImuStampBackwards:
      return "imu_stamp_backwards";
    case InputIssue::kImuStampJump:
      return "imu_stamp_jump";
    case InputIssue::kImuImplausible:
      return "imu_implausible";
    case InputIssue::kImuGap:
      return "imu_gap";
    case InputIssue::kImuSaturated:
      return "imu_saturated";
    case InputIssue::kCount:
      break;
  }
  return "?";
}

bool refuses(InputIssue issue) {
  switch (issue) {
    case InputIssue::kCloudBehindImu:
    case InputIssue::kCloudEmpty:
    case InputIssue::kCloudNonFinite:
    case InputIssue::kImuGap:
    case InputIssue::kImuSaturated:
      return false;
    default:
      return true;
  }
}

StampOrder::Verdict StampOrder::check(int64_t stamp_ns) const {
  if (!started_) return Verdict::kOk;
  if (stamp_ns == last_ns_) return Verdict::kRepeated;
  if (stamp_ns < last_ns_) return Verdict::kBackwards;
  if (stamp_ns - last_ns_ <= max_jump_ns_) return Verdict::kOk;
  // Confirmed: the held stamp and this one are in order and close, so the stream jumped.
  if (held_ns_ && stamp_ns > *held_ns_ && stamp_ns - *held_ns_ <= max_jump_ns_) return Verdict::kOk;
  return Verdict::kJump;
}

void StampOrder::accept(int64_t stamp_ns) {
  started_ = true;
  last_ns_ = stamp_ns;
  held_ns_.reset();
}

void StampOrder::holdJump(int64_t stamp_ns) { held_ns_ = stamp_ns; }

std::optional<InputIssue> checkImuValues(const ImuSample& s, const InputLimits& limits) {
  const double accel = s.linear_acceleration.cwiseAbs().maxCoeff();
  const double gyro = s.angular_velocity.cwiseAbs().maxCoeff();
  if (accel > 2 * limits.imu_accel_range || gyro > 2 * limits.imu_gyro_range)
    return InputIssue::kImuImplausible;
  constexpr double kSaturated = 0.99;  // of full scale: a clipped axis reads at its limit
  if (accel >= kSaturated * limits.imu_accel_range || gyro >= kSaturated * limits.imu_gyro_range)
    return InputIssue::kImuSaturated;
  return std::nullopt;
}

void InputIssueLog::report(InputIssue issue, int64_t stamp_ns, const std::string& what) {
  const size_t k = static_cast<size_t>(issue);
  ++counts_[k];
  if (const auto line = logs_[k].report(stamp_ns, std::string(toString(issue)) + ": " + what);
      line && sink_)
    sink_(*line);
}

std::vector<std::pair<std::string, uint64_t>> InputIssueLog::seen() const {
  std::vector<std::pair<std::string, uint64_t>> out;
  for (size_t k = 0; k < kInputIssueCount; ++k)
    if (const uint64_t n = counts_[k]; n > 0) out.emplace_back(toString(InputIssue(k)), n);
  return out;
}

std::vector<std::string> InputIssueLog::finish() {
  std::vector<std::string> out;
  for (size_t k = 0; k < kInputIssueCount; ++k)
    if (auto line = logs_[k].finish()) out.push_back(toString(InputIssue(k)) + (": " + *line));
  return out;
}

CloudChecks::CloudChecks(const InputLimits& limits, InputIssueLog& log)
    : limits_(limits), log_(log), order_(secondsToNs(limits.max_stamp_jump)) {}

Refusal CloudChecks::refuse(InputIssue issue, int64_t stamp_ns, std::string what) {
  log_.report(issue, stamp_ns, "cloud refused: " + what);
  return {issue, std::move(what)};
}

std::optional<Refusal> CloudChecks::beforeDecode(int64_t stamp_ns, uint64_t points,
                                                 int64_t newest_imu_ns) {
  if (points > limits_.max_cloud_points)
    return refuse(InputIssue::kCloudTooLarge, stamp_ns,
                  std::to_string(points) + " points, more than input.max_cloud_points " +
                      std::to_string(limits_.max_cloud_points));
  // A stamp that does not advance (a restarted recording, a duplicate) would send the
  // estimator back in time.
  const std::string stamp = "stamp " + std::to_string(stamp_ns) + " ns";
  const std::string previous = " the previous cloud's " + std::to_string(order_.last()) + " ns";
  switch (order_.check(stamp_ns)) {
    case StampOrder::Verdict::kRepeated:
      return refuse(InputIssue::kCloudStampRepeated, stamp_ns, stamp + " repeats" + previous);
    case StampOrder::Verdict::kBackwards:
      return refuse(InputIssue::kCloudStampBackwards, stamp_ns, stamp + " is not after" + previous);
    case StampOrder::Verdict::kJump:
      order_.holdJump(stamp_ns);
      return refuse(InputIssue::kCloudStampJump, stamp_ns,
                    stamp + " jumps " + std::to_string((stamp_ns - order_.last()) * 1e-9) +
                        " s past" + previous +
                        " (input.max_stamp_jump): held until the next cloud confirms it");
    case StampOrder::Verdict::kOk:
      break;
  }
  if (newest_imu_ns == INT64_MIN) return std::nullopt;  // no IMU yet: the scan waits for it
  const double ahead = (stamp_ns - newest_imu_ns) * 1e-9;
  const std::string offset = " (input.max_clock_offset " + std::to_string(limits_.max_clock_offset);
  if (ahead > limits_.max_clock_offset)
    return refuse(InputIssue::kCloudAheadOfImu, stamp_ns,
                  "stamped " + std::to_string(ahead) + " s after the newest IMU sample" + offset +
                      "): the LiDAR and IMU clocks disagree, or the IMU stopped");
  if (-ahead > limits_.max_clock_offset)
    log_.report(InputIssue::kCloudBehindImu, stamp_ns,
                "cloud stamped " + std::to_string(-ahead) + " s before the newest IMU sample" +
                    offset + "): accepted, but check the LiDAR-IMU time synchronisation");
  return std::nullopt;
}

Refusal CloudChecks::malformed(int64_t stamp_ns, const std::string& what) {
  return refuse(InputIssue::kCloudMalformed, stamp_ns, what);
}

void CloudChecks::decoded(int64_t stamp_ns, const Scan& scan, const io::DecodeStats& stats) {
  order_.accept(stamp_ns);
  if (scan.points.empty())
    log_.report(InputIssue::kCloudEmpty, stamp_ns,
                "cloud of " + std::to_string(scan.input_point_count) + " points has no finite one");
  else if (stats.non_finite_points > 0)
    log_.report(InputIssue::kCloudNonFinite, stamp_ns,
                std::to_string(stats.non_finite_points) + " of " +
                    std::to_string(scan.input_point_count) +
                    " points not finite or without a usable time (FILTERED)");
}

ImuChecks::ImuChecks(const InputLimits& limits, double max_imu_gap, AccelUnit accel_unit,
                     InputIssueLog& log)
    : limits_(limits),
      max_imu_gap_(max_imu_gap),
      accel_unit_(accel_unit),
      log_(log),
      order_(secondsToNs(limits.max_stamp_jump)) {}

bool ImuChecks::found(InputIssue issue, int64_t stamp_ns, const std::string& what) {
  const bool refused = refuses(issue);
  log_.report(issue, stamp_ns, std::string(refused ? "IMU sample refused: " : "") + what);
  return !refused;
}

bool ImuChecks::admit(const io::ImuMessage& imu) {
  const int64_t stamp = imu.header.stamp_ns;
  if (!std::isfinite(imu.angular_velocity.sum()) || !std::isfinite(imu.linear_acceleration.sum()))
    return found(InputIssue::kImuNonFinite, stamp, "a value is NaN or Inf");
  const auto previous = [&] {  // built only for a problem: IMU comes at hundreds of Hz
    return " the previous sample's " + std::to_string(order_.last()) + " ns";
  };
  switch (order_.check(stamp)) {
    case StampOrder::Verdict::kRepeated:
      return found(InputIssue::kImuStampRepeated, stamp, "stamp repeats" + previous());
    case StampOrder::Verdict::kBackwards:
      return found(InputIssue::kImuStampBackwards, stamp, "stamp is before" + previous());
    case StampOrder::Verdict::kJump:
      order_.holdJump(stamp);
      return found(InputIssue::kImuStampJump, stamp,
                   "stamp jumps " + std::to_string((stamp - order_.last()) * 1e-9) + " s past" +
                       previous() +
                       " (input.max_stamp_jump): held until the next sample confirms it");
    case StampOrder::Verdict::kOk:
      break;
  }
  const ImuSample sample = io::toImuSample(imu, accel_unit_);
  if (const std::optional<InputIssue> values = checkImuValues(sample, limits_)) {
    if (*values == InputIssue::kImuImplausible)
      return found(*values, stamp,
                   "beyond twice the full scale (input.imu_accel_range_g, "
                   "input.imu_gyro_range_deg): not a measurement");
    found(*values, stamp,
          "an axis at the full scale (input.imu_accel_range_g, input.imu_gyro_range_deg): "
          "clipped, accepted");
  }
  if (order_.started()) {
    const double gap = (stamp - order_.last()) * 1e-9;
    if (gap > max_imu_gap_)
      found(InputIssue::kImuGap, stamp,
            "no IMU sample for " + std::to_string(gap) + " s (health.max_imu_gap " +
                std::to_string(max_imu_gap_) + "): accepted, the scans it spans are degraded");
  }
  order_.accept(stamp);
  return true;
}

}  // namespace stlio::run
