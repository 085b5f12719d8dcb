#include "stlio/core/vehicle_prior.hpp"

#include <Eigen/Geometry>  // cross()

namespace stlio {
namespace {
// Rows y and z of the vehicle frame: the components the prior holds at zero.
Eigen::Matrix<double, 2, 3> lateralAndVertical(const VehiclePriorConfig& c) {
  return c.vehicle_R_body.bottomRows<2>();
}
}  // namespace

Eigen::Vector2d vehicleResidual(const FilterState& x, const Eigen::Vector3d& gyro,
                                const VehiclePriorConfig& config) {
  const Eigen::Vector3d omega = gyro - x.gyro_bias;
  const Eigen::Vector3d reference_velocity =
      x.rotation.transpose() * x.velocity + omega.cross(config.reference_in_body);
  return lateralAndVertical(config) * reference_velocity;
}

VehicleJacobian vehicleJacobian(const FilterState& x, const Eigen::Vector3d& gyro,
                                const VehiclePriorConfig& config) {
  (void)gyro;  // the residual is linear in omega: its derivative does not depend on it
  const Eigen::Matrix<double, 2, 3> S = lateralAndVertical(config);
  const Eigen::Matrix3d Rt = x.rotation.transpose();
  VehicleJacobian J = VehicleJacobian::Zero();
  // (R Exp(dtheta))^T v ~ R^T v + [R^T v]x dtheta
  J.middleCols<3>(err::kRot) = S * skew(Rt * x.velocity);
  J.middleCols<3>(err::kVel) = S * Rt;
  // omega x l = -[l]x omega, omega = gyro - bias: d/dbias = [l]x
  J.middleCols<3>(err::kGyroBias) = S * skew(config.reference_in_body);
  return J;
}

void addVehiclePrior(const FilterState& x, const Eigen::Vector3d& gyro,
                     const VehiclePriorConfig& config, Matrix18d& A, Vector18d& b) {
  if (!config.enabled) return;
  const Eigen::Vector2d r = vehicleResidual(x, gyro, config);
  const VehicleJacobian J = vehicleJacobian(x, gyro, config);
  const double w = 1.0 / (config.velocity_sigma * config.velocity_sigma);
  A.noalias() += w * J.transpose() * J;
  b.noalias() -= w * J.transpose() * r;
}

}  // namespace stlio
