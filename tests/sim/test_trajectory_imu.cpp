#include <catch2/catch.hpp>

#include "stlio/sim/imu_model.hpp"
#include "stlio/sim/trajectory.hpp"

using namespace stlio::sim;

namespace {
TrajectorySpec walkSpec() {
  TrajectorySpec s;
  s.kind = MotionKind::kWalk;
  s.waypoints = {{0, 0}, {20, 0}, {20, 10}, {0, 10}};
  s.loop = true;
  return s;
}
ImuSpec noiseless() {
  ImuSpec s;
  s.gyro_noise_density = s.accel_noise_density = 0;
  s.gyro_bias_walk = s.accel_bias_walk = 0;
  s.gyro_bias_initial = s.accel_bias_initial = 0;
  return s;
}
}  // namespace

TEST_CASE("the stationary start is exactly still") {
  const Trajectory traj(walkSpec(), 10);
  const Eigen::Isometry3d p0 = traj.pose(0);
  for (double t = 0; t <= 2.0; t += 0.01) {
    const KinematicState s = traj.state(t);
    CHECK((s.pose.translation() - p0.translation()).norm() < 1e-12);
    CHECK(s.velocity.norm() < 1e-12);
    CHECK(s.angular_velocity.norm() < 1e-9);
  }
  CHECK((traj.pose(5).translation() - p0.translation()).norm() > 1.0);
}

TEST_CASE("analytic derivatives agree with finite differences") {
  for (MotionKind kind : {MotionKind::kWalk, MotionKind::kVehicle}) {
    TrajectorySpec spec = walkSpec();
    spec.kind = kind;
    const Trajectory traj(spec, 30);
    const double h = 1e-4;
    for (double t = 2.5; t < 30; t += 1.37) {
      const KinematicState s = traj.state(t);
      const Eigen::Vector3d v =
          (traj.pose(t + h).translation() - traj.pose(t - h).translation()) / (2 * h);
      const Eigen::Vector3d a = (traj.state(t + h).velocity - traj.state(t - h).velocity) / (2 * h);
      CHECK((v - s.velocity).norm() < 1e-5);
      CHECK((a - s.acceleration).norm() < 1e-3);
      // Rotation after h at the body rate matches the trajectory's rotation.
      const Eigen::Matrix3d predicted =
          s.pose.linear() *
          Eigen::AngleAxisd(s.angular_velocity.norm() * h, s.angular_velocity.normalized())
              .toRotationMatrix();
      CHECK((predicted - traj.pose(t + h).linear()).norm() < 1e-6);
    }
  }
}

TEST_CASE("a stationary simulated IMU reads gravity") {
  const Trajectory traj(walkSpec(), 3);
  SECTION("noise-free: exactly g up, no rotation") {
    const auto imu = simulateImu(traj, noiseless(), 1);
    for (const auto& s : imu) {
      if (s.time > 2.0) break;
      CHECK(s.linear_acceleration.z() == Approx(stlio::kStandardGravity).epsilon(1e-12));
      CHECK(s.linear_acceleration.head<2>().norm() < 1e-9);
      CHECK(s.angular_velocity.norm() < 1e-9);
    }
  }
  SECTION("default MEMS noise: the mean over the still second is gravity plus the bias") {
    ImuSpec spec;
    std::vector<ImuTruth> truth;
    const auto imu = simulateImu(traj, spec, 42, &truth);
    REQUIRE(imu.size() == 601);  // 200 Hz over [0, 3] s
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& s : imu) {
      if (s.time > 1.9) break;
      mean += s.linear_acceleration;
      ++n;
    }
    mean /= n;
    CHECK(mean.norm() == Approx(stlio::kStandardGravity).margin(0.2));
    CHECK((mean - Eigen::Vector3d(0, 0, stlio::kStandardGravity) - truth[0].accel_bias).norm() <
          0.01);
    CHECK(truth[0].accel_bias.norm() > 0);  // a turn-on bias exists
  }
}

TEST_CASE("noise-free IMU dead-reckoning reproduces the trajectory") {
  // Strapdown integration (midpoint rule, 1 kHz) from the true initial state: any sign or frame
  // error in the specific force or the body rates would drift by metres within seconds.
  TrajectorySpec spec = walkSpec();
  const Trajectory traj(spec, 12);
  ImuSpec imu_spec = noiseless();
  imu_spec.rate = 1000;
  const auto imu = simulateImu(traj, imu_spec, 1);
  Eigen::Matrix3d R = traj.pose(0).linear();
  Eigen::Vector3d p = traj.pose(0).translation(), v = Eigen::Vector3d::Zero();
  for (size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = imu[k + 1].time - imu[k].time;
    const Eigen::Vector3d w = 0.5 * (imu[k].angular_velocity + imu[k + 1].angular_velocity);
    const Eigen::Matrix3d R_next =
        R * (w.norm() > 0 ? Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix()
                          : Eigen::Matrix3d::Identity());
    const Eigen::Vector3d a =
        0.5 * (R * imu[k].linear_acceleration + R_next * imu[k + 1].linear_acceleration) +
        worldGravity();
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R_next;
  }
  const Eigen::Isometry3d end = traj.pose(imu.back().time);
  CHECK((p - end.translation()).norm() < 0.05);
  CHECK(Eigen::AngleAxisd(R.transpose() * end.linear()).angle() < 1e-3);
}
