#pragma once
// What stliod and stlio-run check in every input sample before the estimator sees it, and what
// they do with a bad one: refuse it (it would corrupt the filter or send it back in time) or
// accept it and report (the estimator copes, but someone should know). Each kind has a counter
// (stliod's status topic and stlio-run's summary.json: `input_issues`) and a rate-limited log
// line. The same checks on both sides keep a bag run offline and its replay through the daemon
// giving the same outputs, bad samples included.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stlio/core/imu.hpp"
#include "stlio/core/scan.hpp"
#include "stlio/io/messages.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/run/error_log.hpp"
#include "stlio/run/run_config.hpp"

namespace stlio::run {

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
std::optional<InputIssue> checkImuValues(const ImuSample& sample, const InputLimits& limits);

// Counts the issues and logs them, rate-limited per kind (recording time: the first 5 in full,
// then one per 10 s with the number held back). Each kind must be reported from one thread only
// (the cloud kinds from one, the IMU kinds from another); the counts may be read from any.
class InputIssueLog {
 public:
  using Sink = std::function<void(const std::string& line)>;
  explicit InputIssueLog(Sink sink = {}) : sink_(std::move(sink)) {}
  void report(InputIssue issue, int64_t stamp_ns, const std::string& what);
  uint64_t count(InputIssue issue) const { return counts_[static_cast<size_t>(issue)]; }
  // The kinds seen so far, in enum order, with their totals.
  std::vector<std::pair<std::string, uint64_t>> seen() const;
  // The numbers held back since each kind's last line, as lines (at the end of a run).
  std::vector<std::string> finish();

 private:
  Sink sink_;
  std::array<std::atomic<uint64_t>, kInputIssueCount> counts_{};
  std::array<RateLimitedLog, kInputIssueCount> logs_;
};

// A refused sample: the kind (reported already) and the reason.
struct Refusal {
  InputIssue issue;
  std::string what;
};

// The checks of one point-cloud stream, in arrival order, on one thread.
class CloudChecks {
 public:
  CloudChecks(const InputLimits& limits, InputIssueLog& log);
  // Before decoding (`points` as the message declares them; `newest_imu_ns` the newest accepted
  // IMU stamp at the cloud's arrival, INT64_MIN before the first): the size, the stamp's order
  // and the clock offset. A refusal is reported.
  std::optional<Refusal> beforeDecode(int64_t stamp_ns, uint64_t points, int64_t newest_imu_ns);
  // The decoder threw: reported as kCloudMalformed.
  Refusal malformed(int64_t stamp_ns, const std::string& what);
  // Decoded: the stream goes on from this stamp; an empty cloud or non-finite points reported.
  void decoded(int64_t stamp_ns, const Scan& scan, const io::DecodeStats& stats);

 private:
  Refusal refuse(InputIssue issue, int64_t stamp_ns, std::string what);
  InputLimits limits_;
  InputIssueLog& log_;
  StampOrder order_;
};

// The checks of the IMU stream, in arrival order, on one thread.
class ImuChecks {
 public:
  ImuChecks(const InputLimits& limits, double max_imu_gap, AccelUnit accel_unit,
            InputIssueLog& log);
  // Non-finite values, the stamp's order, values beyond the full scale, a gap. true: pass the
  // sample on (the stream goes on from its stamp); false: refused. Issues are reported.
  bool admit(const io::ImuMessage& imu);
  // The newest accepted stamp, INT64_MIN before the first.
  int64_t newest() const { return order_.started() ? order_.last() : INT64_MIN; }

 private:
  bool found(InputIssue issue, int64_t stamp_ns, const std::string& what);
  InputLimits limits_;
  double max_imu_gap_;
  AccelUnit accel_unit_;
  InputIssueLog& log_;
  StampOrder order_;
};

}  // namespace stlio::run
