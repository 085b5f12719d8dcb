#pragma once
// A ground vehicle's motion prior for the IEKF: its wheels do not slip sideways and it does not
// leave the road, so at its reference point (the rear axle's centre, where a car turns about)
// the velocity has no lateral and no vertical component in the vehicle frame. Two
// pseudo-measurements per iteration say so.
//
// Why: in a degenerate scene (a bare tunnel whose far walls a truck hides) the points barely
// observe the motion along the axis, and the filter can take the gravity a pitch error leaves in
// the accelerometer for forward acceleration; the map, built from the same poses, tilts with it.
// The prior turns a pitch error into a vertical velocity, which the road observes.
// Only true of a vehicle: a walker or a handheld sensor must leave it off.
#include <Eigen/Core>

#include "stlio/core/filter_state.hpp"

namespace stlio {

struct VehiclePriorConfig {
  bool enabled = false;
  double velocity_sigma = 0.01;  // m/s, of the lateral and the vertical velocity
  // The vehicle frame (x forward, y left, z up) in the body (IMU) frame: vehicle vector =
  // vehicle_R_body * body vector.
  Eigen::Matrix3d vehicle_R_body = Eigen::Matrix3d::Identity();
  // The reference point (rear axle centre) from the IMU, body frame, m. At the IMU itself the
  // lateral velocity is yaw rate x its distance ahead of the axle in a turn.
  Eigen::Vector3d reference_in_body = Eigen::Vector3d::Zero();
};

using VehicleJacobian = Eigen::Matrix<double, 2, 18>;

// The reference point's lateral and vertical velocity (m/s, vehicle frame) at state x, the body
// turning at `gyro` (rad/s, body frame, as the gyro reads it: x's gyro bias is removed here).
Eigen::Vector2d vehicleResidual(const FilterState& x, const Eigen::Vector3d& gyro,
                                const VehiclePriorConfig& config);
// Its derivative with respect to the error state (x [+] delta), the reading held fixed.
VehicleJacobian vehicleJacobian(const FilterState& x, const Eigen::Vector3d& gyro,
                                const VehiclePriorConfig& config);

// Adds the prior's terms to a Gauss-Newton system A delta = b about the iterate x (A += J^T W J,
// b -= J^T W r), as the IEKF adds its point terms. Nothing when disabled.
void addVehiclePrior(const FilterState& x, const Eigen::Vector3d& gyro,
                     const VehiclePriorConfig& config, Matrix18d& A, Vector18d& b);

}  // namespace stlio
