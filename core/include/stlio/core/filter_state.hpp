#pragma once
// The IEKF state on SO(3) x R^15 and its 18-dimensional error state, ordered
// [rotation, position, velocity, gyro bias, accel bias, gravity]. Rotation errors are right
// perturbations: R_true = R * Exp(delta_theta).
#include <Eigen/Core>

#include "stlio/core/so3.hpp"

namespace stlio {

using Vector18d = Eigen::Matrix<double, 18, 1>;
using Matrix18d = Eigen::Matrix<double, 18, 18>;

namespace err {  // offsets into the error state
constexpr int kRot = 0, kPos = 3, kVel = 6, kGyroBias = 9, kAccelBias = 12, kGravity = 15;
}  // namespace err

struct FilterState {
  double time = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world_R_body
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.80665);
  Matrix18d cov = Matrix18d::Identity();

  FilterState plus(const Vector18d& delta) const;   // this [+] delta (covariance unchanged)
  Vector18d minus(const FilterState& other) const;  // this [-] other
};

}  // namespace stlio
