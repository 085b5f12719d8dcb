#pragma once
// Strapdown inertial integration between two IMU samples (midpoint rule on SO(3) x R^6).
#include <Eigen/Core>

#include "stlio/core/imu.hpp"
#include "stlio/core/so3.hpp"

namespace stlio {

struct NavState {
  double time = 0;
  Eigen::Matrix3d world_R_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

struct ImuBiases {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
};

// Advances `state` from sample a to sample b (a.time == state.time is assumed).
void integrate(NavState& state, const ImuSample& a, const ImuSample& b, const ImuBiases& biases,
               const Eigen::Vector3d& gravity);

}  // namespace stlio
