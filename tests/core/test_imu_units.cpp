#include <catch2/catch.hpp>

#include "stlio/core/imu.hpp"

using stlio::AccelUnit;
using stlio::ImuSample;

namespace {
std::vector<ImuSample> still(double magnitude, double jitter, int count = 200) {
  std::vector<ImuSample> samples;
  for (int i = 0; i < count; ++i) {
    ImuSample s;
    s.time = 100.0 + i * 0.005;
    const double wobble = (i % 2 == 0 ? 1.0 : -1.0) * jitter;
    s.linear_acceleration = Eigen::Vector3d(0.01, -0.02, magnitude + wobble);
    samples.push_back(s);
  }
  return samples;
}
}  // namespace

TEST_CASE("accel unit check accepts matching units") {
  auto si = stlio::checkAccelUnits(still(9.81, 0.02), AccelUnit::kMetersPerSecondSquared);
  CHECK(si.evaluated);
  CHECK(si.consistent);
  auto g = stlio::checkAccelUnits(still(1.0, 0.002), AccelUnit::kStandardGravity);
  CHECK(g.evaluated);
  CHECK(g.consistent);
}

TEST_CASE("accel unit check warns when the static magnitude contradicts the config") {
  auto wrong_si = stlio::checkAccelUnits(still(1.0, 0.002), AccelUnit::kMetersPerSecondSquared);
  CHECK(wrong_si.evaluated);
  CHECK_FALSE(wrong_si.consistent);
  CHECK_THAT(wrong_si.message, Catch::Contains("looks like g"));
  auto wrong_g = stlio::checkAccelUnits(still(9.8, 0.02), AccelUnit::kStandardGravity);
  CHECK_FALSE(wrong_g.consistent);
  CHECK_THAT(wrong_g.message, Catch::Contains("looks like m/s^2"));
}

TEST_CASE("accel unit check stays silent while the sensor moves") {
  auto moving = stlio::checkAccelUnits(still(9.81, 3.0), AccelUnit::kStandardGravity);
  CHECK_FALSE(moving.evaluated);
  CHECK(moving.consistent);
}

TEST_CASE("g samples are scaled to SI") {
  ImuSample raw;
  raw.linear_acceleration = Eigen::Vector3d(0, 0, 1.0);
  CHECK(stlio::toSi(raw, AccelUnit::kStandardGravity).linear_acceleration.z() ==
        Approx(stlio::kStandardGravity));
  CHECK(stlio::toSi(raw, AccelUnit::kMetersPerSecondSquared).linear_acceleration.z() == 1.0);
}
