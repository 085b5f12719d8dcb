#include <catch2/catch.hpp>

#include "stlio/io/imu_convert.hpp"

TEST_CASE("IMU messages become SI samples stamped by their header") {
  stlio::io::ImuMessage m;
  m.header.stamp_ns = 1700000000123456789LL;
  m.angular_velocity = Eigen::Vector3d(0.1, -0.2, 0.3);
  m.linear_acceleration = Eigen::Vector3d(0.0, 0.0, 1.0);  // 1 g straight up
  const auto si = stlio::io::toImuSample(m, stlio::AccelUnit::kMetersPerSecondSquared);
  CHECK(si.time == Approx(1700000000.123456789).epsilon(1e-15));
  CHECK(si.angular_velocity == m.angular_velocity);
  CHECK(si.linear_acceleration.z() == 1.0);
  const auto g = stlio::io::toImuSample(m, stlio::AccelUnit::kStandardGravity);
  CHECK(g.linear_acceleration.z() == Approx(stlio::kStandardGravity));
  CHECK(g.angular_velocity == m.angular_velocity);  // rates are never rescaled
}
