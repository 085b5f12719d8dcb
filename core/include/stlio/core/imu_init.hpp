#pragma once
// IMU initialisation: gravity direction and gyro bias from the stationary start, with a flagged
// fallback (gravity from the mean specific force) when the sequence starts moving.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "stlio/core/imu.hpp"

namespace stlio {

struct ImuInitOptions {
  double window = 1.0;          // s of samples used from the first one
  double max_gyro_std = 0.02;   // rad/s: above this the sensor was not still
  double max_accel_std = 0.15;  // m/s^2
};

struct ImuInit {
  bool ok = false;          // false: too few samples in the window
  bool stationary = false;  // false: the fallback was used (biases not observable)
  double time = 0;          // time of the last sample used
  Eigen::Matrix3d world_R_body = Eigen::Matrix3d::Identity();  // gravity-aligned, zero yaw
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -kStandardGravity);  // world frame
  double accel_scale = 1.0;  // |mean specific force| / standard gravity (1 for a good unit)
  std::string message;       // why the fallback was taken, or what failed
};

// Samples in SI units, in time order.
ImuInit initializeImu(const std::vector<ImuSample>& samples, const ImuInitOptions& options = {});

}  // namespace stlio
