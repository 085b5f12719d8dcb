#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "stlio/core/filter_state.hpp"
#include "stlio/core/vehicle_prior.hpp"

using namespace stlio;

namespace {

FilterState turningState() {
  FilterState x;
  x.rotation = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  x.velocity = Eigen::Vector3d(8.0, 5.0, 0.3);
  x.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  return x;
}

VehiclePriorConfig mountedConfig() {
  VehiclePriorConfig c;
  c.enabled = true;
  // The IMU 1.5 m ahead of the rear axle, 0.4 m above it, its axes turned 3 deg about z.
  c.reference_in_body = Eigen::Vector3d(-1.5, 0.1, -0.4);
  c.vehicle_R_body = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return c;
}

}  // namespace

TEST_CASE("vehicle prior: the residual is the reference point's lateral and vertical velocity") {
  VehiclePriorConfig c;
  c.enabled = true;
  FilterState x;  // level, facing x
  x.velocity = Eigen::Vector3d(10, 0, 0);
  CHECK(vehicleResidual(x, Eigen::Vector3d::Zero(), c).norm() < 1e-12);
  x.velocity = Eigen::Vector3d(10, 0.5, -0.2);
  CHECK((vehicleResidual(x, Eigen::Vector3d::Zero(), c) - Eigen::Vector2d(0.5, -0.2)).norm() <
        1e-12);
  // Turning at 0.3 rad/s with the IMU 1.5 m ahead of the axle: the IMU slides sideways at
  // 0.45 m/s while the axle does not.
  c.reference_in_body = Eigen::Vector3d(-1.5, 0, 0);
  x.velocity = Eigen::Vector3d(10, 0.45, 0);
  CHECK(vehicleResidual(x, Eigen::Vector3d(0, 0, 0.3), c).norm() < 1e-12);
}

TEST_CASE("vehicle prior: the Jacobian matches finite differences of the residual") {
  const FilterState x = turningState();
  const VehiclePriorConfig c = mountedConfig();
  const Eigen::Vector3d gyro(0.02, -0.01, 0.3);
  const VehicleJacobian J = vehicleJacobian(x, gyro, c);
  const double h = 1e-6;
  for (int k = 0; k < 18; ++k) {
    Vector18d d = Vector18d::Zero();
    d(k) = h;
    const Eigen::Vector2d numeric =
        (vehicleResidual(x.plus(d), gyro, c) - vehicleResidual(x.plus(-d), gyro, c)) / (2 * h);
    INFO("error-state column " << k);
    CHECK((numeric - J.col(k)).norm() < 1e-6);
  }
}

TEST_CASE("vehicle prior: a Gauss-Newton step removes a lateral velocity, nothing when off") {
  FilterState x;
  x.velocity = Eigen::Vector3d(10, 0.8, 0.0);
  VehiclePriorConfig c;
  c.enabled = true;
  c.velocity_sigma = 0.01;
  // A weak prior on the whole state (1 m/s, 1 rad, ... standard deviations): the pseudo-
  // measurement decides.
  Matrix18d A = Matrix18d::Identity();
  Vector18d b = Vector18d::Zero();
  addVehiclePrior(x, Eigen::Vector3d::Zero(), c, A, b);
  const FilterState after = x.plus(A.ldlt().solve(b));
  CHECK(std::abs(vehicleResidual(after, Eigen::Vector3d::Zero(), c)(0)) < 0.01);
  CHECK(std::abs(after.velocity.x() - 10) < 0.1);  // the forward speed is not its business

  c.enabled = false;
  Matrix18d A0 = Matrix18d::Identity();
  Vector18d b0 = Vector18d::Zero();
  addVehiclePrior(x, Eigen::Vector3d::Zero(), c, A0, b0);
  CHECK(A0 == Matrix18d::Identity());
  CHECK(b0.isZero());
}
