#include "input_checks.hpp"

#include <cmath>

namespace stlio::daemon {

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

std::optional<InputIssue> checkImuValues(const ImuSample& s, const run::InputLimits& limits) {
  const double accel = s.linear_acceleration.cwiseAbs().maxCoeff();
  const double gyro = s.angular_velocity.cwiseAbs().maxCoeff();
  if (accel > 2 * limits.imu_accel_range || gyro > 2 * limits.imu_gyro_range)
    return InputIssue::kImuImplausible;
  constexpr double kSaturated = 0.99;  // of full scale: a clipped axis reads at its limit
  if (accel >= kSaturated * limits.imu_accel_range || gyro >= kSaturated * limits.imu_gyro_range)
    return InputIssue::kImuSaturated;
  return std::nullopt;
}

}  // namespace stlio::daemon
