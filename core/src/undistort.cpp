#include "stlio/core/undistort.hpp"

namespace stlio {

std::vector<Eigen::Vector3d> undistortToEnd(const Scan& scan,
                                            const std::vector<MotionSegment>& segments,
                                            const Eigen::Matrix3d& end_rotation,
                                            const Eigen::Vector3d& end_position,
                                            const Eigen::Isometry3d& body_T_lidar) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(scan.points.size());
  const Eigen::Matrix3d end_R_world = end_rotation.transpose();
  // Points are mostly in time order: walk the segments forward, step back when needed.
  size_t k = 0;
  for (const ScanPoint& p : scan.points) {
    const Eigen::Vector3d body = body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z);
    if (segments.empty()) {
      out.push_back(body);
      continue;
    }
    const double t = scan.start_time + p.time;
    while (k + 1 < segments.size() && segments[k + 1].time <= t) ++k;
    while (k > 0 && segments[k].time > t) --k;
    Eigen::Matrix3d R;
    Eigen::Vector3d pos;
    poseAt(segments[k], t, &R, &pos);
    out.push_back(end_R_world * (R * body + pos - end_position));
  }
  return out;
}

}  // namespace stlio
