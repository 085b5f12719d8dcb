// livox_ros_driver(2)/CustomMsg -> stlio::Scan: absolute point time = timebase + offset_time.
#include <cmath>

#include "stlio/io/point_cloud_decode.hpp"
#include "sweep_time.hpp"

namespace stlio::io {

// point_num is informative only: the points array is self-describing in the ROS serialization, so
// it is the authority (a disagreeing point_num would otherwise have to be guessed around).
Scan decodeLivoxCustom(const LivoxCustomMessage& msg, DecodeStats* stats) {
  Scan scan;
  scan.header_stamp_ns = msg.header.stamp_ns;
  scan.input_point_count = static_cast<uint32_t>(msg.points.size());
  scan.points.reserve(msg.points.size());
  std::vector<int64_t> abs_ns;
  abs_ns.reserve(msg.points.size());
  uint32_t non_finite = 0;
  for (size_t i = 0; i < msg.points.size(); ++i) {
    const LivoxPoint& lp = msg.points[i];
    if (!std::isfinite(lp.x) || !std::isfinite(lp.y) || !std::isfinite(lp.z)) {
      ++non_finite;
      continue;
    }
    ScanPoint sp;
    sp.x = lp.x;
    sp.y = lp.y;
    sp.z = lp.z;
    sp.intensity = lp.reflectivity;
    sp.index = static_cast<uint32_t>(i);
    sp.ring = lp.line;
    scan.points.push_back(sp);
    abs_ns.push_back(static_cast<int64_t>(msg.timebase) + lp.offset_time);
  }
  detail::applySweepTimes(detail::fromAbsoluteNs(abs_ns), scan);
  if (stats != nullptr) {
    stats->time_used = TimeConvention::kOffsetTime;
    stats->non_finite_points = non_finite;
  }
  return scan;
}

}  // namespace stlio::io
