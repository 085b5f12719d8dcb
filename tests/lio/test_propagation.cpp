#include <catch2/catch.hpp>

#include "stlio/core/imu_propagation.hpp"
#include "stlio/sim/imu_model.hpp"
#include "stlio/sim/trajectory.hpp"

using namespace stlio;

namespace {
sim::TrajectorySpec walk() {
  sim::TrajectorySpec s;
  s.waypoints = {{0, 0}, {20, 0}, {20, 10}};
  s.stationary_start = 0.5;
  return s;
}

FilterState trueState(const sim::Trajectory& traj, double t) {
  const sim::KinematicState k = traj.state(t);
  FilterState s;
  s.time = t;
  s.rotation = k.pose.linear();
  s.position = k.pose.translation();
  s.velocity = k.velocity;
  s.gravity = sim::worldGravity();
  s.cov = Matrix18d::Identity() * 1e-9;
  return s;
}

// Propagates from t0 for `span` seconds; returns the final state.
FilterState run(const sim::Trajectory& traj, const std::vector<ImuSample>& imu, double t0,
                double span, const ImuNoise& noise) {
  FilterState s = trueState(traj, t0);
  for (size_t k = 0; k + 1 < imu.size(); ++k) {
    if (imu[k + 1].time <= t0) continue;
    if (imu[k].time >= t0 + span) break;
    propagate(s, imu[k], imu[k + 1], noise, t0 + span);
  }
  return s;
}
}  // namespace

TEST_CASE("noise-free propagation follows the analytic trajectory") {
  const sim::Trajectory traj(walk(), 8);
  sim::ImuSpec spec;
  spec.gyro_noise_density = spec.accel_noise_density = 0;
  spec.gyro_bias_walk = spec.accel_bias_walk = 0;
  spec.gyro_bias_initial = spec.accel_bias_initial = 0;
  const auto imu = sim::simulateImu(traj, spec, 1);
  const FilterState s = run(traj, imu, 3.0, 1.0, {});
  const sim::KinematicState truth = traj.state(4.0);
  CHECK(s.time == Approx(4.0));
  CHECK((s.position - truth.pose.translation()).norm() < 2e-3);
  CHECK((s.velocity - truth.velocity).norm() < 5e-3);
  CHECK(logSo3(s.rotation.transpose() * truth.pose.linear()).norm() < 1e-3);
}

TEST_CASE("with MEMS noise, the 1 s error stays within what the covariance explains") {
  const sim::Trajectory traj(walk(), 8);
  sim::ImuSpec spec;  // default MEMS noise; the turn-on bias is what the filter must carry
  std::vector<sim::ImuTruth> truth_bias;
  const auto imu = sim::simulateImu(traj, spec, 9, &truth_bias);
  ImuNoise noise;
  noise.gyro = spec.gyro_noise_density;
  noise.accel = spec.accel_noise_density;
  noise.gyro_bias_walk = spec.gyro_bias_walk;
  noise.accel_bias_walk = spec.accel_bias_walk;
  FilterState s0 = trueState(traj, 3.0);
  // The filter starts with the true biases and a covariance that matches their uncertainty.
  const size_t k0 = 600;  // t = 3.0 s at 200 Hz
  s0.gyro_bias = truth_bias[k0].gyro_bias;
  s0.accel_bias = truth_bias[k0].accel_bias;
  s0.cov = Matrix18d::Identity() * 1e-12;
  FilterState s = s0;
  for (size_t k = k0; k + 1 < imu.size() && imu[k].time < 4.0; ++k)
    propagate(s, imu[k], imu[k + 1], noise, 4.0);
  const Eigen::Vector3d error = s.position - traj.state(4.0).pose.translation();
  const double sigma = std::sqrt(s.cov.block<3, 3>(err::kPos, err::kPos).trace());
  INFO("position error " << error.norm() << " m, predicted sigma " << sigma << " m");
  CHECK(error.norm() < 4 * sigma + 1e-3);  // + the midpoint rule's own error
  CHECK(sigma < 0.05);
}

TEST_CASE("poseAt extrapolates a segment with constant rate and acceleration") {
  MotionSegment seg;
  seg.time = 10;
  seg.velocity = Eigen::Vector3d(1, 0, 0);
  seg.acceleration = Eigen::Vector3d(0, 2, 0);
  seg.angular_velocity = Eigen::Vector3d(0, 0, 0.5);
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  poseAt(seg, 10.5, &R, &p);
  CHECK(p.x() == Approx(0.5));
  CHECK(p.y() == Approx(0.25));
  CHECK(logSo3(R).z() == Approx(0.25));
}

TEST_CASE("propagation: constant turn and free fall") {
  FilterState s;
  s.gravity = Eigen::Vector3d(0, 0, -kStandardGravity);
  ImuSample a, b;
  a.angular_velocity = b.angular_velocity = Eigen::Vector3d(0, 0, 0.5);
  // Reading zero specific force means free fall under gravity.
  for (int i = 0; i < 100; ++i) {
    a.time = i * 0.01;
    b.time = (i + 1) * 0.01;
    propagate(s, a, b, {}, b.time);
  }
  CHECK(s.time == Approx(1.0));
  CHECK(logSo3(s.rotation).z() == Approx(0.5));
  CHECK(s.position.z() == Approx(-0.5 * kStandardGravity));
  CHECK(s.velocity.z() == Approx(-kStandardGravity));
}
