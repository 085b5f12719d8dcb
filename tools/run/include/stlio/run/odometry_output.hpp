#pragma once
// ScanResult -> the runner's per-scan outputs: nav_msgs/Odometry and the TUM pose.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "stlio/core/lio.hpp"
#include "stlio/io/messages.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/run_config.hpp"

namespace stlio::run {

// Absolute seconds -> ns, converting the whole seconds and the fraction separately so that the
// result is as exact as the double (a plain llround(t * 1e9) loses ~100 ns at epoch times).
int64_t secondsToNs(double seconds);

// ROS pose covariance (row-major 6x6, order x y z rx ry rz) from the core's (rotation, position)
// block order: the blocks are swapped, nothing else changes. The rotation block stays the core's
// error convention (R_true = R Exp(delta), i.e. about the body axes), as FAST-LIO publishes it.
std::array<double, 36> rosPoseCovariance(const Eigen::Matrix<double, 6, 6>& rot_pos_cov);
// Its inverse (the DDS recorder rebuilds the core's covariance from the odometry).
Eigen::Matrix<double, 6, 6> corePoseCovariance(const std::array<double, 36>& ros_cov);

// Header stamp = result.time (the scan's last point), frames from the config. Twist in the child
// (body) frame as ROS defines it: the world-frame velocity rotated into the body. The twist
// covariance is all zeros: the core gives no velocity covariance.
io::OdometryMessage toOdometry(const ScanResult& result, const OutputConfig& frames);

io::StampedPose toStampedPose(const ScanResult& result);

}  // namespace stlio::run
