#include <catch2/catch.hpp>

#include "stlio/core/imu_propagation.hpp"
#include "stlio/core/undistort.hpp"
#include "stlio/sim/imu_model.hpp"
#include "stlio/sim/scenario.hpp"
#include "stlio/sim/sweep.hpp"

using namespace stlio;

namespace {
const char* kScene = R"(
name: undistort
duration: 4
sensor: {model: vlp16, range_noise: 0, dropout: 0}
trajectory:
  motion: vehicle
  speed: 12
  acceleration: 6
  stationary_start: 0
  waypoints: [[0, 0], [60, 0], [60, 60]]
  loop: false
world:
  boxes:
    - {center: [20, 9, 3], size: [40, 2, 6]}
    - {center: [20, -9, 3], size: [40, 2, 6], yaw_deg: 3}
    - {center: [70, 30, 3], size: [2, 60, 6]}
  cylinders:
    - {center: [30, 5], radius: 0.4, height: 4}
)";
}  // namespace

TEST_CASE("undistortion of a simulated sweep recovers the static geometry") {
  const sim::Scenario sc = sim::parseScenario(kScene, "test");
  const sim::Trajectory traj(sc.trajectory, sc.duration);
  const sim::World world(sc.ground, sc.statics, sc.objects);
  sim::ImuSpec imu_spec;
  imu_spec.gyro_noise_density = imu_spec.accel_noise_density = 0;
  imu_spec.gyro_bias_walk = imu_spec.accel_bias_walk = 0;
  imu_spec.gyro_bias_initial = imu_spec.accel_bias_initial = 0;
  const auto imu = sim::simulateImu(traj, imu_spec, 1);

  const uint64_t sweep_index = 25;  // 2.5 s in: ~12 m/s
  const sim::SimulatedSweep sweep = sim::simulateSweep(world, traj, sc.sensor, 1, sweep_index);
  Scan scan;
  scan.start_time = sweep.start_time;
  for (const sim::RayReturn& r : sweep.rays) {
    if (!r.returned) continue;
    ScanPoint p;
    p.x = r.point.x();
    p.y = r.point.y();
    p.z = r.point.z();
    p.time = r.firing.time;
    p.index = static_cast<uint32_t>(scan.points.size());
    scan.points.push_back(p);
  }
  scan.end_time = sweep.end_time;
  REQUIRE(scan.points.size() > 10000);

  // Propagate from the true state at sweep start through the (noise-free) IMU.
  const sim::KinematicState k0 = traj.state(scan.start_time);
  FilterState s;
  s.time = scan.start_time;
  s.rotation = k0.pose.linear();
  s.position = k0.pose.translation();
  s.velocity = k0.velocity;
  s.gravity = sim::worldGravity();
  std::vector<MotionSegment> segments;
  for (size_t k = 0; k + 1 < imu.size() && imu[k].time < scan.end_time; ++k)
    if (imu[k + 1].time > s.time)
      segments.push_back(propagate(s, imu[k], imu[k + 1], {}, scan.end_time));
  REQUIRE(s.time == Approx(scan.end_time));

  const auto body = undistortToEnd(scan, segments, s.rotation, s.position, sc.sensor.body_T_lidar);
  const Eigen::Isometry3d end_pose = traj.pose(scan.end_time);
  double worst = 0, worst_raw = 0;
  for (size_t i = 0; i < body.size(); ++i) {
    worst = std::max(worst, world.staticDistance(end_pose * body[i]));
    // Without undistortion every point would be taken at the end pose.
    const Eigen::Vector3d raw =
        sc.sensor.body_T_lidar *
        Eigen::Vector3d(scan.points[i].x, scan.points[i].y, scan.points[i].z);
    worst_raw = std::max(worst_raw, world.staticDistance(end_pose * raw));
  }
  INFO("worst distance to the scene: undistorted " << worst << " m, raw " << worst_raw << " m");
  CHECK(worst < 0.02);
  CHECK(worst_raw > 0.5);  // 12 m/s over a 0.1 s sweep: the correction matters
}

TEST_CASE("undistortToEnd places each point with its segment's pose, at small and large angles") {
  // The end-frame shortcut must equal poseAt's pose for every point: tiny rates (the series
  // branch), rates that turn more than 0.1 rad within a segment (sin / cos), points before the
  // first segment and after the last.
  for (const double rate : {0.0, 1e-9, 0.7, 25.0}) {
    std::vector<MotionSegment> segments;
    for (int k = 0; k < 4; ++k) {
      MotionSegment s;
      s.time = 10.0 + 0.025 * k;
      s.rotation = Eigen::AngleAxisd(0.3 * k + 0.1, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
      s.position = Eigen::Vector3d(1.0 * k, -2.0, 0.5 * k);
      s.velocity = Eigen::Vector3d(3, -1, 0.2 * k);
      s.acceleration = Eigen::Vector3d(0.5, 0.1, -9.8);
      s.angular_velocity = rate * Eigen::Vector3d(0.3 * k - 0.5, 0.8, -0.2).normalized();
      segments.push_back(s);
    }
    Scan scan;
    scan.start_time = 9.99;
    scan.end_time = 10.12;
    for (int i = 0; i < 3000; ++i) {
      ScanPoint p;
      p.x = static_cast<float>(5.0 + 0.01 * i);
      p.y = static_cast<float>(-3.0 + 0.002 * i);
      p.z = static_cast<float>(1.0 - 0.001 * i);
      p.time = 0.13 * i / 3000.0;
      scan.points.push_back(p);
    }
    const Eigen::Matrix3d end_rotation =
        Eigen::AngleAxisd(0.9, Eigen::Vector3d(0, 1, 1).normalized()).matrix();
    const Eigen::Vector3d end_position(4, 5, 6);
    Eigen::Isometry3d body_T_lidar = Eigen::Isometry3d::Identity();
    body_T_lidar.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).matrix();
    body_T_lidar.translation() = Eigen::Vector3d(0.1, 0, 0.3);
    const auto out = undistortToEnd(scan, segments, end_rotation, end_position, body_T_lidar);
    REQUIRE(out.size() == scan.points.size());
    double worst = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      const ScanPoint& p = scan.points[i];
      const double t = scan.start_time + p.time;
      size_t k = 0;
      while (k + 1 < segments.size() && segments[k + 1].time <= t) ++k;
      Eigen::Matrix3d R;
      Eigen::Vector3d pos;
      poseAt(segments[k], t, &R, &pos);
      const Eigen::Vector3d expected =
          end_rotation.transpose() *
          (R * (body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z)) + pos - end_position);
      worst = std::max(worst, (out[i] - expected).norm());
    }
    INFO("angular rate " << rate << " rad/s: worst difference " << worst << " m");
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("undistortToEnd's small-angle series is exact to double rounding at its 0.1 rad edge") {
  // One segment, no translation: a unit point comes out as Exp(w tau) applied to it. Just below
  // 0.1 rad the series is used, just above sin and cos; both must match AngleAxis to a few ulps.
  // That pins the coefficients down to the a^6 term (2e-10 there: 0.2 % off in it fails); the
  // a^8 term (3e-14) only keeps the rounding.
  for (const double angle : {0.0999, 0.1001, 1e-4}) {
    MotionSegment s;
    s.time = 5.0;
    const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    s.angular_velocity = axis * (angle / 0.05);
    Scan scan;
    scan.start_time = 5.0;
    scan.end_time = 5.1;
    ScanPoint p;
    const Eigen::Vector3d v = Eigen::Vector3d(0.6, 0.0, 0.8);
    p.x = 0.6f;
    p.y = 0.0f;
    p.z = 0.8f;
    p.time = 0.05;
    scan.points.push_back(p);
    const auto out = undistortToEnd(scan, {s}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                                    Eigen::Isometry3d::Identity());
    const Eigen::Vector3d expected =
        Eigen::AngleAxisd(angle, axis) * Eigen::Vector3d(v.cast<float>().cast<double>());
    INFO("angle " << angle << " rad");
    CHECK((out[0] - expected).norm() < 1e-15);
  }
}
