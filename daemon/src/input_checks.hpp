#pragma once
// What stliod checks in every input sample before the estimator sees it, and what it does with
// a bad one: refuse it (it would corrupt the filter or send it back in time) or accept it and
// report (the estimator copes, but someone should know). Each kind has a counter on the status
// topic (`input_issues`) and a rate-limited log line. Pure checks: the pipeline owns the
// counters and calls these on the thread that owns the stream (IMU callback, decode thread).
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "stlio/core/imu.hpp"
#include "stlio/run/run_config.hpp"

namespace stlio::daemon {

enum class InputIssue : uint8_t {
  // Clouds, refused (labels all FILTERED, with the reason):
  kCloudMalformed,       // not decodable: sizes disagree, fields unknown / overlapping / missing
  kCloudTooLarge,        // more points than input.max_cloud_points
  kCloudStampRepeated,   // the previous cloud's stamp again
  kCloudStampBackwards,  // before the previous cloud's stamp
  kCloudStampJump,       // more than input.max_stamp_jump after the previous one, unconfirmed
  kCloudAheadOfImu,      // more than input.max_clock_offset after the newest IMU sample
  // Clouds, accepted:
  kCloudBehindImu,  // more than input.max_clock_offset before the newest IMU sample
  kCloudEmpty,      // no finite point
  kCloudNonFinite,  // some points NaN / Inf, or with no usable time (those are FILTERED)
  // IMU, refused:
  kImuNonFinite,
  kImuStampRepeated,
  kImuStampBackwards,
  kImuStampJump,    // more than input.max_stamp_jump after the previous sample, unconfirmed
  kImuImplausible,  // beyond twice the configured measurement range: not a measurement
  // IMU, accepted:
  kImuGap,        // more than health.max_imu_gap after the previous sample
  kImuSaturated,  // at (99 % of) the configured measurement range
  kCount
};
constexpr size_t kInputIssueCount = static_cast<size_t>(InputIssue::kCount);

const char* toString(InputIssue issue);  // snake case: cloud_malformed, imu_gap, ...
bool refuses(InputIssue issue);          // the sample is not passed on

// Order of one stream's stamps. A stamp far after the previous one is held back until the next
// stamp confirms that the stream goes on from there (a real outage), so that one corrupt stamp
// in the future cannot make every later sample look "backwards".
class StampOrder {
 public:
  enum class Verdict { kOk, kRepeated, kBackwards, kJump };
  explicit StampOrder(int64_t max_jump_ns) : max_jump_ns_(max_jump_ns) {}
  Verdict check(int64_t stamp_ns) const;
  void accept(int64_t stamp_ns);    // after check() gave kOk and the sample was taken
  void holdJump(int64_t stamp_ns);  // after check() gave kJump
  bool started() const { return started_; }
  int64_t last() const { return last_ns_; }

 private:
  int64_t max_jump_ns_;
  bool started_ = false;
  int64_t last_ns_ = 0;
  std::optional<int64_t> held_ns_;  // a jumped stamp waiting for confirmation
};

// An IMU sample's values (SI units) against the configured measurement ranges: nothing,
// kImuImplausible or kImuSaturated.
std::optional<InputIssue> checkImuValues(const ImuSample& sample, const run::InputLimits& limits);

}  // namespace stlio::daemon
