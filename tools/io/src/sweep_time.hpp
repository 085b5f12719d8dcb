#pragma once
// Internal: per-point sweep times kept as an integer reference plus double offsets, so that
// relative times keep full double precision even though absolute epoch seconds (~1.7e9) resolve
// only ~0.2 us in a double.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "stlio/core/scan.hpp"

namespace stlio::io::detail {

// Absolute time of point i = ref_ns + offsets[i] seconds.
struct SweepTimes {
  int64_t ref_ns = 0;
  std::vector<double> offsets;
};

inline double nsToSeconds(int64_t ns) {
  // Split so that the integer seconds and the nanoseconds are converted separately.
  int64_t sec = ns / 1000000000;
  int64_t rem = ns % 1000000000;
  if (rem < 0) {
    rem += 1000000000;
    sec -= 1;
  }
  return static_cast<double>(sec) + static_cast<double>(rem) * 1e-9;
}

// Absolute nanoseconds -> SweepTimes relative to the earliest point (exact differences).
inline SweepTimes fromAbsoluteNs(const std::vector<int64_t>& abs_ns) {
  SweepTimes times;
  if (abs_ns.empty()) return times;
  times.ref_ns = *std::min_element(abs_ns.begin(), abs_ns.end());
  times.offsets.reserve(abs_ns.size());
  for (int64_t ns : abs_ns) times.offsets.push_back(static_cast<double>(ns - times.ref_ns) * 1e-9);
  return times;
}

// Fills Scan::start_time / end_time and ScanPoint::time (= absolute - start_time). A scan without
// points gets start = end = its header stamp.
inline void applySweepTimes(const SweepTimes& times, Scan& scan) {
  if (scan.points.empty()) {
    scan.start_time = scan.end_time = nsToSeconds(scan.header_stamp_ns);
    return;
  }
  const auto [lo, hi] = std::minmax_element(times.offsets.begin(), times.offsets.end());
  const double ref = nsToSeconds(times.ref_ns);
  scan.start_time = ref + *lo;
  scan.end_time = ref + *hi;
  for (size_t i = 0; i < scan.points.size(); ++i) scan.points[i].time = times.offsets[i] - *lo;
}

}  // namespace stlio::io::detail
