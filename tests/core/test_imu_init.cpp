#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "stlio/core/imu_init.hpp"

using namespace stlio;

namespace {
std::vector<ImuSample> tilted(double gyro_jitter, int count = 400) {
  const Eigen::Matrix3d world_R_body = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()) *
                                        Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY()))
                                           .toRotationMatrix();
  std::vector<ImuSample> out;
  for (int i = 0; i < count; ++i) {
    ImuSample s;
    s.time = 5.0 + i * 0.005;
    s.angular_velocity = Eigen::Vector3d(0.01, -0.02, 0.005) +
                         Eigen::Vector3d::Constant((i % 2 ? 1 : -1) * gyro_jitter);
    s.linear_acceleration = world_R_body.transpose() * Eigen::Vector3d(0, 0, kStandardGravity);
    out.push_back(s);
  }
  return out;
}
}  // namespace

TEST_CASE("stationary start gives gravity direction and gyro bias") {
  const ImuInit init = initializeImu(tilted(0.001));
  REQUIRE(init.ok);
  CHECK(init.stationary);
  // 201 samples in the 1 s window: the alternating jitter leaves 0.001 / 201 per axis.
  CHECK((init.gyro_bias - Eigen::Vector3d(0.01, -0.02, 0.005)).norm() < 1e-5);
  // The measured specific force maps onto +z.
  const Eigen::Vector3d up = init.world_R_body * tilted(0)[0].linear_acceleration;
  CHECK(up.normalized().z() == Approx(1.0).epsilon(1e-12));
  CHECK(init.accel_scale == Approx(1.0));
}

TEST_CASE("a moving start falls back and says so") {
  const ImuInit init = initializeImu(tilted(0.5));
  REQUIRE(init.ok);
  CHECK_FALSE(init.stationary);
  CHECK(init.gyro_bias.norm() == 0);
  CHECK_THAT(init.message, Catch::Contains("not still"));
  CHECK_FALSE(initializeImu({}).ok);
}
