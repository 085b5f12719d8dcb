#include "stlio/run/error_log.hpp"

#include "stlio/run/timing_csv.hpp"  // formatStamp

namespace stlio::run {

RateLimitedLog::RateLimitedLog(int burst, int64_t interval_ns)
    : burst_(burst), interval_ns_(interval_ns) {}

std::optional<std::string> RateLimitedLog::report(int64_t stamp_ns, const std::string& what) {
  ++count_;
  const bool in_burst = count_ <= static_cast<uint64_t>(burst_);
  if (!in_burst && stamp_ns - last_report_ns_ < interval_ns_) {
    ++suppressed_;
    return std::nullopt;
  }
  last_report_ns_ = stamp_ns;
  std::string line = "stamp " + formatStamp(stamp_ns) + ": " + what;
  if (suppressed_ > 0) line += " (" + std::to_string(suppressed_) + " similar held back)";
  if (count_ == static_cast<uint64_t>(burst_))
    line += " (further ones at most every " + std::to_string(interval_ns_ / 1'000'000'000) + " s)";
  suppressed_ = 0;
  return line;
}

std::optional<std::string> RateLimitedLog::finish() {
  if (suppressed_ == 0) return std::nullopt;
  const std::string line =
      std::to_string(suppressed_) + " more held back, " + std::to_string(count_) + " in all";
  suppressed_ = 0;
  return line;
}

}  // namespace stlio::run
