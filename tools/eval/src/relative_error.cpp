#include "stlio/eval/relative_error.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stlio::eval {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Through the quaternion (atan2), which stays accurate for small angles, unlike acos(trace).
double rotationAngle(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle(); }

}  // namespace

std::vector<double> cumulativePathLength(const Trajectory& poses) {
  std::vector<double> out(poses.size(), 0.0);
  for (size_t k = 1; k < poses.size(); ++k) {
    out[k] = out[k - 1] + (poses[k].position - poses[k - 1].position).norm();
  }
  return out;
}

RelativeError relativeError(const Trajectory& gt, const Trajectory& est, double distance) {
  if (!(distance > 0.0)) throw std::invalid_argument("RPE distance must be > 0");
  if (gt.size() != est.size()) {
    throw std::invalid_argument("relativeError needs associated trajectories of equal size");
  }
  RelativeError result;
  result.distance = distance;
  const std::vector<double> dist = cumulativePathLength(gt);
  std::vector<double> trans;
  std::vector<double> rot;
  for (size_t i = 0; i < gt.size(); ++i) {
    const auto it = std::lower_bound(dist.begin() + static_cast<std::ptrdiff_t>(i), dist.end(),
                                     dist[i] + distance);
    if (it == dist.end()) break;  // later starts have even less path left
    const auto j = static_cast<size_t>(it - dist.begin());
    const double length = dist[j] - dist[i];
    const Eigen::Isometry3d delta_gt = gt[i].transform().inverse() * gt[j].transform();
    const Eigen::Isometry3d delta_est = est[i].transform().inverse() * est[j].transform();
    const Eigen::Isometry3d error = delta_est.inverse() * delta_gt;
    trans.push_back(error.translation().norm() / length * 100.0);
    rot.push_back(rotationAngle(error.linear()) * kRadToDeg / length);
  }
  result.segments = trans.size();
  result.translation_percent = summarise(std::move(trans));
  result.rotation_deg_per_m = summarise(std::move(rot));
  return result;
}

}  // namespace stlio::eval
