// Time-convention names, parsing and auto-detection from the PointField list.
#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "stlio/io/cloud_layout.hpp"
#include "stlio/io/point_cloud_decode.hpp"

namespace stlio::io {
namespace {

bool hasField(const PointCloud2Message& cloud, const char* name) {
  return std::any_of(cloud.fields.begin(), cloud.fields.end(),
                     [name](const PointField& f) { return f.name == name; });
}

}  // namespace

const char* toString(TimeConvention convention) {
  switch (convention) {
    case TimeConvention::kAuto:
      return "auto";
    case TimeConvention::kTimeSeconds:
      return "time";
    case TimeConvention::kTNanoseconds:
      return "t";
    case TimeConvention::kOffsetTime:
      return "offset_time";
    case TimeConvention::kTimestampAbsolute:
      return "timestamp";
    case TimeConvention::kSecNsecAbsolute:
      return "time_sec_nsec";
    case TimeConvention::kAzimuth:
      return "azimuth";
  }
  return "unknown";
}

TimeConvention parseTimeConvention(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (TimeConvention c :
       {TimeConvention::kAuto, TimeConvention::kTimeSeconds, TimeConvention::kTNanoseconds,
        TimeConvention::kOffsetTime, TimeConvention::kTimestampAbsolute,
        TimeConvention::kSecNsecAbsolute, TimeConvention::kAzimuth}) {
    if (lower == toString(c)) return c;
  }
  throw std::invalid_argument("unknown time convention '" + text +
                              "' (expected one of auto, time, t, offset_time, timestamp, "
                              "time_sec_nsec, azimuth)");
}

// The order prefers absolute stamps (no dependence on what the header stamp means), then the
// integer relative conventions, then Velodyne's float `time`.
TimeConvention detectTimeConvention(const PointCloud2Message& cloud, bool allow_azimuth_time) {
  if (hasField(cloud, "timestamp")) return TimeConvention::kTimestampAbsolute;
  if (hasField(cloud, "time_sec") && hasField(cloud, "time_nsec")) {
    return TimeConvention::kSecNsecAbsolute;
  }
  if (hasField(cloud, "t")) return TimeConvention::kTNanoseconds;
  if (hasField(cloud, "offset_time")) return TimeConvention::kOffsetTime;
  if (hasField(cloud, "time")) return TimeConvention::kTimeSeconds;
  if (allow_azimuth_time) return TimeConvention::kAzimuth;
  throw DecodeError("cloud has no per-point time field (fields: " + fieldNames(cloud) +
                    "); set time convention to one of time, t, offset_time, timestamp, "
                    "time_sec_nsec, or enable azimuth reconstruction");
}

}  // namespace stlio::io
