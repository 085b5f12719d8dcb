// Generic sensor_msgs/PointCloud2 -> stlio::Scan, driven only by the PointField list.
#include <algorithm>
#include <cmath>
#include <optional>

#include "azimuth_time.hpp"
#include "stlio/io/cloud_layout.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "sweep_time.hpp"

namespace stlio::io {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;
// `timestamp` values above this are nanoseconds: 1e12 s is ~31,700 years, 1e12 ns is 17 minutes
// after the epoch, so no real recording is ambiguous.
constexpr double kTimestampNsThreshold = 1e12;
// Per-point times beyond these cannot belong to a sweep; such points are dropped (and counted
// with the non-finite ones) before any arithmetic could overflow: relative times within
// 1000 s of the stamp, absolute ones from the epoch to 2^62 ns (year 2116).
constexpr int64_t kMaxRelativeNs = 1000000000000;
constexpr double kMaxRelativeSeconds = 1000.0;
constexpr int64_t kMaxAbsoluteNs = int64_t{1} << 62;
constexpr int64_t kMaxAbsoluteSeconds = kMaxAbsoluteNs / 1000000000;
// A cloud whose kept points span more than this is not one sweep (a wrong time convention or
// a corrupted field): refused rather than handed to the estimator as a sweep of minutes.
constexpr double kMaxSweepSeconds = 10.0;

// The time field(s) a convention reads; nullptr where it reads none.
struct TimeFieldNames {
  const char* primary = nullptr;
  const char* secondary = nullptr;
};

TimeFieldNames timeFieldNames(TimeConvention convention) {
  switch (convention) {
    case TimeConvention::kTimeSeconds:
      return {"time", nullptr};
    case TimeConvention::kTNanoseconds:
      return {"t", nullptr};
    case TimeConvention::kOffsetTime:
      return {"offset_time", nullptr};
    case TimeConvention::kTimestampAbsolute:
      return {"timestamp", nullptr};
    case TimeConvention::kSecNsecAbsolute:
      return {"time_sec", "time_nsec"};
    case TimeConvention::kAuto:
    case TimeConvention::kAzimuth:
      break;
  }
  return {};
}

TimeConvention resolveConvention(const PointCloud2Message& cloud, const CloudLayout& layout,
                                 const CloudDecodeOptions& options) {
  const TimeConvention convention = options.time == TimeConvention::kAuto
                                        ? detectTimeConvention(cloud, options.allow_azimuth_time)
                                        : options.time;
  const TimeFieldNames names = timeFieldNames(convention);
  for (const char* name : {names.primary, names.secondary}) {
    if (name != nullptr && !layout.has(name)) {
      throw DecodeError(std::string("time convention '") + toString(convention) +
                        "' needs field '" + name +
                        "', which the cloud lacks (fields: " + fieldNames(cloud) + ")");
    }
  }
  return convention;
}

// Raw per-point time values of the kept points, in the unit the convention stores them.
struct RawTimes {
  std::vector<int64_t> ns;     // t, offset_time (relative); time_sec+time_nsec (absolute)
  std::vector<double> values;  // time (s, relative); timestamp (s or ns, absolute)
  std::vector<detail::AzimuthPoint> azimuth;  // kAzimuth
};

bool integerNsConvention(TimeConvention c) {
  return c == TimeConvention::kTNanoseconds || c == TimeConvention::kOffsetTime ||
         c == TimeConvention::kSecNsecAbsolute;
}

// Reads one field as integer nanoseconds; false for a non-finite float value.
bool readNs(const FieldAccess& access, const uint8_t* point, int64_t& out) {
  if (!access.isInteger() && !std::isfinite(access.asDouble(point))) return false;
  out = access.asInt64(point);
  return true;
}

// Relative conventions: the stamp is the sweep start, or the sweep end (then the latest point
// lands on the stamp).
detail::SweepTimes relativeNs(const std::vector<int64_t>& rel_ns, int64_t stamp_ns,
                              StampPosition stamp) {
  int64_t base = stamp_ns;
  if (stamp == StampPosition::kSweepEnd && !rel_ns.empty()) {
    base -= *std::max_element(rel_ns.begin(), rel_ns.end());
  }
  std::vector<int64_t> abs_ns;
  abs_ns.reserve(rel_ns.size());
  for (int64_t ns : rel_ns) abs_ns.push_back(base + ns);
  return detail::fromAbsoluteNs(abs_ns);
}

detail::SweepTimes relativeSeconds(std::vector<double> rel_s, int64_t stamp_ns,
                                   StampPosition stamp) {
  if (stamp == StampPosition::kSweepEnd && !rel_s.empty()) {
    const double latest = *std::max_element(rel_s.begin(), rel_s.end());
    for (double& s : rel_s) s -= latest;
  }
  return {stamp_ns, std::move(rel_s)};
}

detail::SweepTimes absoluteTimestamps(const std::vector<double>& values) {
  double largest = 0.0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  if (largest > kTimestampNsThreshold) {
    std::vector<int64_t> abs_ns;
    abs_ns.reserve(values.size());
    for (double v : values) abs_ns.push_back(std::llround(v));
    return detail::fromAbsoluteNs(abs_ns);
  }
  return {0, values};  // offsets are the epoch seconds: v - v_min stays exact (Sterbenz)
}

detail::SweepTimes sweepTimes(TimeConvention convention, const RawTimes& raw, int64_t stamp_ns,
                              const CloudDecodeOptions& options) {
  switch (convention) {
    case TimeConvention::kTNanoseconds:
    case TimeConvention::kOffsetTime:
      return relativeNs(raw.ns, stamp_ns, options.stamp);
    case TimeConvention::kSecNsecAbsolute:
      return detail::fromAbsoluteNs(raw.ns);
    case TimeConvention::kTimeSeconds:
      return relativeSeconds(raw.values, stamp_ns, options.stamp);
    case TimeConvention::kTimestampAbsolute:
      return absoluteTimestamps(raw.values);
    case TimeConvention::kAzimuth: {
      std::vector<double> rel_s = detail::sweptAngles(raw.azimuth, options.clockwise);
      for (double& s : rel_s) s = s / kTwoPi * options.sweep_period;
      return relativeSeconds(std::move(rel_s), stamp_ns, options.stamp);
    }
    case TimeConvention::kAuto:
      break;
  }
  throw DecodeError("internal: unresolved time convention");
}

uint16_t toRing(int64_t value) {
  return static_cast<uint16_t>(std::clamp<int64_t>(value, 0, 65535));
}

}  // namespace

Scan decodePointCloud2(const PointCloud2Message& cloud, const CloudDecodeOptions& options,
                       DecodeStats* stats) {
  const CloudLayout layout(cloud);
  const TimeConvention convention = resolveConvention(cloud, layout, options);
  const FieldAccess fx = *layout.field("x");
  const FieldAccess fy = *layout.field("y");
  const FieldAccess fz = *layout.field("z");
  const std::optional<FieldAccess> f_intensity = layout.firstField({"intensity", "reflectivity"});
  const std::optional<FieldAccess> f_ring = layout.firstField({"ring", "line", "laser_id"});
  const TimeFieldNames names = timeFieldNames(convention);
  const std::optional<FieldAccess> f_time =
      names.primary != nullptr ? layout.field(names.primary) : std::nullopt;
  const std::optional<FieldAccess> f_time2 =
      names.secondary != nullptr ? layout.field(names.secondary) : std::nullopt;
  const bool ns_times = integerNsConvention(convention);

  Scan scan;
  scan.header_stamp_ns = cloud.header.stamp_ns;
  scan.input_point_count = cloud.width * cloud.height;
  scan.points.reserve(scan.input_point_count);
  RawTimes raw;
  uint32_t non_finite = 0;

  for (uint32_t row = 0; row < cloud.height; ++row) {
    for (uint32_t col = 0; col < cloud.width; ++col) {
      const uint8_t* p = layout.point(row, col);
      ScanPoint sp;
      sp.x = fx.asFloat(p);
      sp.y = fy.asFloat(p);
      sp.z = fz.asFloat(p);
      if (!std::isfinite(sp.x) || !std::isfinite(sp.y) || !std::isfinite(sp.z)) {
        ++non_finite;
        continue;
      }
      // A finite point with a non-finite time cannot be placed in the sweep: dropped and counted
      // with the non-finite points rather than failing the whole cloud.
      if (ns_times) {
        int64_t ns = 0;
        if (!readNs(*f_time, p, ns)) {
          ++non_finite;
          continue;
        }
        if (f_time2) {  // time_sec + time_nsec
          int64_t nsec = 0;
          if (!readNs(*f_time2, p, nsec) || ns < 0 || ns >= kMaxAbsoluteSeconds || nsec < 0 ||
              nsec >= 1000000000) {
            ++non_finite;
            continue;
          }
          ns = ns * 1000000000 + nsec;
        } else if (ns < -kMaxRelativeNs || ns > kMaxRelativeNs) {
          ++non_finite;
          continue;
        }
        raw.ns.push_back(ns);
      } else if (f_time) {
        const double value = f_time->asDouble(p);
        const bool absolute = convention == TimeConvention::kTimestampAbsolute;
        if (!std::isfinite(value) ||
            (absolute ? !(value >= 0 && value < static_cast<double>(kMaxAbsoluteNs))
                      : !(std::abs(value) <= kMaxRelativeSeconds))) {
          ++non_finite;
          continue;
        }
        raw.values.push_back(value);
      }
      sp.index = row * cloud.width + col;
      if (f_intensity) sp.intensity = f_intensity->asFloat(p);
      if (f_ring) sp.ring = toRing(f_ring->asInt64(p));
      if (convention == TimeConvention::kAzimuth) {
        const uint32_t group = f_ring ? sp.ring : (cloud.height > 1 ? row : 0);
        raw.azimuth.push_back({sp.x, sp.y, group});
      }
      scan.points.push_back(sp);
    }
  }

  const detail::SweepTimes times = sweepTimes(convention, raw, scan.header_stamp_ns, options);
  if (!times.offsets.empty()) {
    const auto [lo, hi] = std::minmax_element(times.offsets.begin(), times.offsets.end());
    if (*hi - *lo > kMaxSweepSeconds)
      throw DecodeError("point times span " + std::to_string(*hi - *lo) + " s (" +
                        toString(convention) + "), more than one sweep can (" +
                        std::to_string(kMaxSweepSeconds) +
                        " s): check input.time_convention, or a time field is corrupted");
  }
  detail::applySweepTimes(times, scan);
  if (stats != nullptr) {
    stats->time_used = convention;
    stats->non_finite_points = non_finite;
  }
  return scan;
}

}  // namespace stlio::io
