#include "stlio/core/undistort.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace stlio {
namespace {

// One segment's motion expressed in the end frame, so a point costs one small rotation, one
// matrix-vector product and a polynomial in tau (poseAt builds two 3 x 3 matrices per point).
struct EndFrameSegment {
  double time = 0;
  Eigen::Matrix3d rotation;      // end_R_world * segment rotation
  Eigen::Vector3d offset;        // end_R_world * (segment position - end position)
  Eigen::Vector3d velocity;      // end_R_world * velocity
  Eigen::Vector3d half_accel;    // end_R_world * acceleration / 2
  Eigen::Vector3d angular_rate;  // body frame
};

// Exp([w]x) * v by Rodrigues' formula, without a 3 x 3 matrix. Within one IMU interval the angle
// is small (10 rad/s over 5 ms is 0.05 rad): there the series of sin(a)/a and (1 - cos(a))/a^2,
// cut after the a^8 term, are exact to double rounding (the next terms are below 1e-17).
Eigen::Vector3d rotateBy(const Eigen::Vector3d& w, const Eigen::Vector3d& v) {
  const double a2 = w.squaredNorm();
  double s, c;
  if (a2 < 1e-2) {
    s = 1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0 * (1.0 - a2 / 72.0)));
    c = 0.5 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0 * (1.0 - a2 / 90.0))));
  } else {
    const double a = std::sqrt(a2);
    s = std::sin(a) / a;
    c = (1.0 - std::cos(a)) / a2;
  }
  const Eigen::Vector3d wv = w.cross(v);
  return v + s * wv + c * w.cross(wv);
}

}  // namespace

std::vector<Eigen::Vector3d> undistortToEnd(const Scan& scan,
                                            const std::vector<MotionSegment>& segments,
                                            const Eigen::Matrix3d& end_rotation,
                                            const Eigen::Vector3d& end_position,
                                            const Eigen::Isometry3d& body_T_lidar) {
  std::vector<Eigen::Vector3d> out(scan.points.size());
  const Eigen::Matrix3d end_R_world = end_rotation.transpose();
  std::vector<EndFrameSegment> local(segments.size());
  for (size_t k = 0; k < segments.size(); ++k) {
    const MotionSegment& s = segments[k];
    local[k] = EndFrameSegment{s.time,
                               end_R_world * s.rotation,
                               end_R_world * (s.position - end_position),
                               end_R_world * s.velocity,
                               0.5 * (end_R_world * s.acceleration),
                               s.angular_velocity};
  }
  // Chunks in parallel; within a chunk, points are mostly in time order: find the first one's
  // segment by bisection, then walk forward (or back) from it.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, scan.points.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& range) {
                      size_t k = 0;
                      if (!local.empty()) {
                        const double t0 = scan.start_time + scan.points[range.begin()].time;
                        const auto it = std::upper_bound(
                            local.begin(), local.end(), t0,
                            [](double t, const EndFrameSegment& s) { return t < s.time; });
                        k = it == local.begin() ? 0 : static_cast<size_t>(it - local.begin()) - 1;
                      }
                      for (size_t i = range.begin(); i < range.end(); ++i) {
                        const ScanPoint& p = scan.points[i];
                        const Eigen::Vector3d body = body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z);
                        if (local.empty()) {
                          out[i] = body;
                          continue;
                        }
                        const double t = scan.start_time + p.time;
                        while (k + 1 < local.size() && local[k + 1].time <= t) ++k;
                        while (k > 0 && local[k].time > t) --k;
                        const EndFrameSegment& s = local[k];
                        const double tau = t - s.time;
                        out[i] = s.rotation * rotateBy(s.angular_rate * tau, body) + s.offset +
                                 (s.velocity + s.half_accel * tau) * tau;
                      }
                    });
  return out;
}

}  // namespace stlio
