#include "stlio/core/undistort.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace stlio {

std::vector<Eigen::Vector3d> undistortToEnd(const Scan& scan,
                                            const std::vector<MotionSegment>& segments,
                                            const Eigen::Matrix3d& end_rotation,
                                            const Eigen::Vector3d& end_position,
                                            const Eigen::Isometry3d& body_T_lidar) {
  std::vector<Eigen::Vector3d> out(scan.points.size());
  const Eigen::Matrix3d end_R_world = end_rotation.transpose();
  // Chunks in parallel; within a chunk, points are mostly in time order: find the first one's
  // segment by bisection, then walk forward (or back) from it.
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, scan.points.size(), 1024),
      [&](const tbb::blocked_range<size_t>& range) {
        size_t k = 0;
        if (!segments.empty()) {
          const double t0 = scan.start_time + scan.points[range.begin()].time;
          const auto it =
              std::upper_bound(segments.begin(), segments.end(), t0,
                               [](double t, const MotionSegment& s) { return t < s.time; });
          k = it == segments.begin() ? 0 : static_cast<size_t>(it - segments.begin()) - 1;
        }
        for (size_t i = range.begin(); i < range.end(); ++i) {
          const ScanPoint& p = scan.points[i];
          const Eigen::Vector3d body = body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z);
          if (segments.empty()) {
            out[i] = body;
            continue;
          }
          const double t = scan.start_time + p.time;
          while (k + 1 < segments.size() && segments[k + 1].time <= t) ++k;
          while (k > 0 && segments[k].time > t) --k;
          Eigen::Matrix3d R;
          Eigen::Vector3d pos;
          poseAt(segments[k], t, &R, &pos);
          out[i] = end_R_world * (R * body + pos - end_position);
        }
      });
  return out;
}

}  // namespace stlio
