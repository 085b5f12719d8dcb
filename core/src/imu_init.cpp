#include "stlio/core/imu_init.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace stlio {

ImuInit initializeImu(const std::vector<ImuSample>& samples, const ImuInitOptions& options) {
  ImuInit init;
  if (samples.empty()) {
    init.message = "no IMU samples";
    return init;
  }
  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero(), sum_a = sum_w;
  Eigen::Vector3d sq_w = Eigen::Vector3d::Zero(), sq_a = sq_w;
  size_t n = 0;
  for (const ImuSample& s : samples) {
    if (s.time - samples.front().time > options.window) break;
    sum_w += s.angular_velocity;
    sum_a += s.linear_acceleration;
    sq_w += s.angular_velocity.cwiseAbs2();
    sq_a += s.linear_acceleration.cwiseAbs2();
    init.time = s.time;
    ++n;
  }
  if (n < 10) {
    init.message =
        "fewer than 10 IMU samples in the first " + std::to_string(options.window) + " s";
    return init;
  }
  const Eigen::Vector3d mean_w = sum_w / n, mean_a = sum_a / n;
  const double std_w = std::sqrt(std::max(0.0, (sq_w / n - mean_w.cwiseAbs2()).maxCoeff()));
  const double std_a = std::sqrt(std::max(0.0, (sq_a / n - mean_a.cwiseAbs2()).maxCoeff()));
  init.ok = true;
  init.stationary = std_w <= options.max_gyro_std && std_a <= options.max_accel_std;
  // At rest the accelerometer reads -gravity in the body frame: rotate it onto +z (no yaw).
  init.world_R_body =
      Eigen::Quaterniond::FromTwoVectors(mean_a.normalized(), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  init.accel_scale = mean_a.norm() / kStandardGravity;
  if (init.stationary) {
    init.gyro_bias = mean_w;
  } else {
    init.message = "IMU not still at start (gyro std " + std::to_string(std_w) +
                   " rad/s, accel std " + std::to_string(std_a) +
                   " m/s^2): gravity from the mean specific force, gyro bias unknown";
  }
  return init;
}

}  // namespace stlio
