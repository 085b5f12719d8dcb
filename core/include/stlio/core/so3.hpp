#pragma once
// Rotation-group helpers shared by the integrators and the filter.
#include <Eigen/Core>

namespace stlio {

Eigen::Matrix3d skew(const Eigen::Vector3d& v);                  // [v]x
Eigen::Matrix3d expSo3(const Eigen::Vector3d& rotation_vector);  // exponential map
Eigen::Vector3d logSo3(const Eigen::Matrix3d& rotation);         // its inverse, |angle| <= pi

}  // namespace stlio
