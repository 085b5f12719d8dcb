#pragma once
// Comparison of a decoded stlio::Scan against the Python side's expected values.
#include <catch2/catch.hpp>
#include <cstring>
#include <unordered_map>

#include "expected_file.hpp"
#include "stlio/core/scan.hpp"

namespace stlio::io::test {

// Point times are compared relative to the scan start, where a double resolves far below 1 ns;
// absolute start/end times are epoch seconds (~1.7e9), which a double resolves to ~0.24 us.
constexpr double kRelativeTimeTolerance = 1e-9;
constexpr double kAbsoluteTimeTolerance = 1e-6;

inline uint32_t bits(float value) {
  uint32_t b = 0;
  std::memcpy(&b, &value, sizeof b);
  return b;
}

inline void checkPoint(const ScanPoint& got, const ExpectedPoint& want) {
  INFO("point index " << want.index);
  CHECK(got.index == want.index);
  CHECK(bits(got.x) == bits(want.x));
  CHECK(bits(got.y) == bits(want.y));
  CHECK(bits(got.z) == bits(want.z));
  CHECK(bits(got.intensity) == bits(want.intensity));
  CHECK(got.ring == want.ring);
  CHECK(std::abs(got.time - want.time) <= kRelativeTimeTolerance);
}

inline void checkScan(const Scan& scan, const ExpectedScan& want) {
  INFO("message " << want.msg_index);
  CHECK(scan.header_stamp_ns == want.stamp_ns);
  CHECK(scan.input_point_count == want.input_points);
  CHECK(std::abs(scan.start_time - want.start_time) <= kAbsoluteTimeTolerance);
  CHECK(std::abs(scan.end_time - want.end_time) <= kAbsoluteTimeTolerance);
  if (!want.sampled) {
    REQUIRE(scan.points.size() == want.points.size());
    for (size_t i = 0; i < want.points.size(); ++i) checkPoint(scan.points[i], want.points[i]);
    return;
  }
  REQUIRE(scan.points.size() == want.input_points - want.non_finite);
  std::unordered_map<uint32_t, const ScanPoint*> by_index;
  for (const ScanPoint& p : scan.points) by_index[p.index] = &p;
  for (const ExpectedPoint& p : want.points) {
    INFO("sampled point index " << p.index);
    REQUIRE(by_index.count(p.index) == 1);
    checkPoint(*by_index.at(p.index), p);
  }
}

}  // namespace stlio::io::test
