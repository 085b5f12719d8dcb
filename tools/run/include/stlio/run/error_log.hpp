#pragma once
// Rate limiting of recurring per-message problems (clouds that cannot be decoded): the first few
// are reported in full, then at most one per `interval` of recording time with the number held
// back, so that a bag with a systematic problem does not flood the terminal. Recording time, not
// wall time, keeps the reports identical between runs.
#include <cstdint>
#include <optional>
#include <string>

namespace stlio::run {

class RateLimitedLog {
 public:
  explicit RateLimitedLog(int burst = 5, int64_t interval_ns = 10'000'000'000);
  // Returns the line to print (without newline), or nothing when held back.
  std::optional<std::string> report(int64_t stamp_ns, const std::string& what);
  // How many were held back since the last line, as a line; nothing when none.
  std::optional<std::string> finish();
  uint64_t count() const { return count_; }

 private:
  int burst_;
  int64_t interval_ns_;
  uint64_t count_ = 0;
  uint64_t suppressed_ = 0;
  int64_t last_report_ns_ = 0;
};

}  // namespace stlio::run
