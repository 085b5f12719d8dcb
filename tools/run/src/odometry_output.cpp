#include "stlio/run/odometry_output.hpp"

#include <cmath>

namespace stlio::run {

int64_t secondsToNs(double seconds) {
  const double whole = std::floor(seconds);
  const double fraction = seconds - whole;  // exact: both are within the double's precision
  return static_cast<int64_t>(whole) * 1000000000 + std::llround(fraction * 1e9);
}

// ROS index i (x y z rx ry rz) is core index kFromRos[i] (rx ry rz x y z).
constexpr int kFromRos[6] = {3, 4, 5, 0, 1, 2};

Eigen::Matrix<double, 6, 6> corePoseCovariance(const std::array<double, 36>& ros_cov) {
  Eigen::Matrix<double, 6, 6> out;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) out(kFromRos[i], kFromRos[j]) = ros_cov[i * 6 + j];
  }
  return out;
}

std::array<double, 36> rosPoseCovariance(const Eigen::Matrix<double, 6, 6>& rot_pos_cov) {
  std::array<double, 36> out{};
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) out[i * 6 + j] = rot_pos_cov(kFromRos[i], kFromRos[j]);
  }
  return out;
}

io::OdometryMessage toOdometry(const ScanResult& result, const OutputConfig& frames) {
  io::OdometryMessage odom;
  odom.header.stamp_ns = secondsToNs(result.time);
  odom.header.frame_id = frames.odom_frame;
  odom.child_frame_id = frames.child_frame;
  odom.position = result.world_T_body.translation();
  odom.orientation = Eigen::Quaterniond(result.world_T_body.rotation()).normalized();
  odom.pose_covariance = rosPoseCovariance(result.pose_cov);
  odom.linear_velocity = result.world_T_body.rotation().transpose() * result.velocity;
  odom.angular_velocity = result.angular_velocity;
  return odom;
}

io::StampedPose toStampedPose(const ScanResult& result) {
  io::StampedPose pose;
  pose.time = result.time;
  pose.position = result.world_T_body.translation();
  pose.orientation = Eigen::Quaterniond(result.world_T_body.rotation()).normalized();
  return pose;
}

}  // namespace stlio::run
