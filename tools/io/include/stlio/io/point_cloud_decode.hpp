#pragma once
// Generic PointCloud2 / CustomMsg decoding into stlio::Scan, driven by the PointField list.
#include <stdexcept>
#include <string>

#include "stlio/core/scan.hpp"
#include "stlio/io/messages.hpp"

namespace stlio::io {

// Raised for a cloud that cannot be decoded; what() names the problem and the fields found.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class TimeConvention {
  kAuto,              // detect from the field names (order below), error if none fits
  kTimeSeconds,       // `time`: float32 s relative to sweep start (Velodyne)
  kTNanoseconds,      // `t`: uint32 ns relative to sweep start (Ouster)
  kOffsetTime,        // `offset_time`: uint32 ns relative to sweep start (Livox PointCloud2)
  kTimestampAbsolute, // `timestamp`: float64 absolute s (Hesai, Livox); ns if values > 1e12
  kSecNsecAbsolute,   // `time_sec` + `time_nsec`: absolute, split (Luminar)
  kAzimuth,           // no time field: reconstructed from azimuth (spinning sensors only)
};

enum class StampPosition { kSweepStart, kSweepEnd };

struct CloudDecodeOptions {
  TimeConvention time = TimeConvention::kAuto;
  StampPosition stamp = StampPosition::kSweepStart;
  // Used by kAzimuth (and kAuto falls back to it only when allow_azimuth_time is set).
  bool allow_azimuth_time = false;
  double sweep_period = 0.1;    // s per revolution
  bool clockwise = true;        // rotation seen from above (+z); Velodyne and Ouster: clockwise
};

struct DecodeStats {
  TimeConvention time_used = TimeConvention::kAuto;
  // Points absent from Scan::points: NaN / Inf coordinates, or a time that is not finite or out
  // of range (relative beyond 1000 s, absolute before the epoch or after 2^62 ns).
  uint32_t non_finite_points = 0;
};

// Throws DecodeError on: unknown datatype codes, fields overlapping or outside point_step, missing
// x/y/z, width*height*point_step != data size, row_step < width*point_step, no usable time, point
// times spanning more than 10 s (not one sweep).
Scan decodePointCloud2(const PointCloud2Message& cloud, const CloudDecodeOptions& options,
                       DecodeStats* stats = nullptr);
Scan decodeLivoxCustom(const LivoxCustomMessage& msg, DecodeStats* stats = nullptr);

// The time convention kAuto would pick, or throws DecodeError naming the fields found.
TimeConvention detectTimeConvention(const PointCloud2Message& cloud, bool allow_azimuth_time);
const char* toString(TimeConvention convention);
// Parses the config spelling: auto, time, t, offset_time, timestamp, time_sec_nsec, azimuth.
TimeConvention parseTimeConvention(const std::string& text);  // throws std::invalid_argument

}  // namespace stlio::io
