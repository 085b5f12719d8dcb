#pragma once
// Wall-clock stage timing for ScanResult::times.
#include <chrono>

namespace stlio {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace stlio
