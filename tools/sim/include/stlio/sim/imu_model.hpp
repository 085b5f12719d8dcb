#pragma once
// IMU readings from the analytic trajectory: body rates and specific force with white noise,
// random-walk biases and an initial bias offset (MEMS-grade defaults, ADIS16448-like).
#include <cstdint>
#include <vector>

#include "stlio/core/imu.hpp"

namespace stlio::sim {

class Trajectory;

struct ImuSpec {
  double rate = 200.0;                  // Hz
  bool in_g = false;                    // publish accelerations in g instead of m/s^2
  double gyro_noise_density = 1.9e-4;   // rad/s/sqrt(Hz)
  double accel_noise_density = 1.9e-3;  // m/s^2/sqrt(Hz)
  double gyro_bias_walk = 2.7e-5;       // rad/s^2/sqrt(Hz)
  double accel_bias_walk = 4.3e-4;      // m/s^3/sqrt(Hz)
  double gyro_bias_initial = 0.003;     // rad/s, sigma of the turn-on bias
  double accel_bias_initial = 0.05;     // m/s^2, sigma of the turn-on bias
};

struct ImuTruth {  // what the noise-free sensor would read, and the biases added
  Eigen::Vector3d gyro_bias, accel_bias;
};

// Samples at t = k / rate for k = 0 .. while t <= duration; times relative to the sequence start.
// Accelerations in SI (conversion to g happens at the writer). `truths` (optional) gets the bias
// of every sample.
std::vector<ImuSample> simulateImu(const Trajectory& trajectory, const ImuSpec& spec, uint64_t seed,
                                   std::vector<ImuTruth>* truths = nullptr);

// Gravity in the simulated world frame (z up).
inline Eigen::Vector3d worldGravity() { return {0, 0, -kStandardGravity}; }

}  // namespace stlio::sim
