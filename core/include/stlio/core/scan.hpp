#pragma once
// A LiDAR sweep as the estimator sees it: finite points in the LiDAR frame, each with its own
// time since the sweep's first point and its position in the input message.
#include <cstdint>
#include <vector>

namespace stlio {

struct ScanPoint {
  float x = 0.f;  // LiDAR frame, metres
  float y = 0.f;
  float z = 0.f;
  float intensity = 0.f;
  double time = 0.0;   // seconds since Scan::start_time (>= 0)
  uint32_t index = 0;  // position in the input message (row-major for organised clouds)
  uint16_t ring = 0;   // laser / line id; 0 when the input has none
};

struct Scan {
  int64_t header_stamp_ns = 0;     // the input message's header stamp, unchanged
  double start_time = 0.0;         // absolute seconds of the earliest point
  double end_time = 0.0;           // absolute seconds of the latest point
  uint32_t input_point_count = 0;  // points in the input message, finite or not
  // Finite points only, in input order. Input points missing here (NaN / Inf coordinates) are
  // accounted for by input_point_count and get the FILTERED label downstream.
  std::vector<ScanPoint> points;
};

}  // namespace stlio
