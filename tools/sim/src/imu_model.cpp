#include "stlio/sim/imu_model.hpp"

#include <cmath>

#include "stlio/sim/random.hpp"
#include "stlio/sim/trajectory.hpp"

namespace stlio::sim {
namespace {
Eigen::Vector3d gaussian3(const CounterRng& rng, uint64_t index) {
  return {rng.gaussian(3 * index), rng.gaussian(3 * index + 1), rng.gaussian(3 * index + 2)};
}
}  // namespace

std::vector<ImuSample> simulateImu(const Trajectory& trajectory, const ImuSpec& spec, uint64_t seed,
                                   std::vector<ImuTruth>* truths) {
  const double dt = 1.0 / spec.rate;
  const CounterRng gyro_noise(seed, kStreamImuGyro), accel_noise(seed, kStreamImuAccel);
  const CounterRng gyro_walk(seed, kStreamImuGyroBias), accel_walk(seed, kStreamImuAccelBias);
  // Index 0 of the walk streams draws the turn-on bias; later indices the random-walk steps.
  Eigen::Vector3d bg = spec.gyro_bias_initial * gaussian3(gyro_walk, 0);
  Eigen::Vector3d ba = spec.accel_bias_initial * gaussian3(accel_walk, 0);
  // Continuous densities to discrete sigmas: white noise sigma_c * sqrt(rate), walk sigma_c *
  // sqrt(dt) per step.
  const double gn = spec.gyro_noise_density * std::sqrt(spec.rate);
  const double an = spec.accel_noise_density * std::sqrt(spec.rate);
  const double gw = spec.gyro_bias_walk * std::sqrt(dt), aw = spec.accel_bias_walk * std::sqrt(dt);

  std::vector<ImuSample> samples;
  const auto count = static_cast<uint64_t>(std::floor(trajectory.duration() * spec.rate + 1e-9));
  samples.reserve(count + 1);
  if (truths) truths->clear();
  for (uint64_t k = 0; k <= count; ++k) {
    const double t = k * dt;
    const KinematicState s = trajectory.state(t);
    const Eigen::Matrix3d world_R_body = s.pose.linear();
    ImuSample sample;
    sample.time = t;
    sample.angular_velocity = s.angular_velocity + bg + gn * gaussian3(gyro_noise, k);
    sample.linear_acceleration = world_R_body.transpose() * (s.acceleration - worldGravity()) + ba +
                                 an * gaussian3(accel_noise, k);
    samples.push_back(sample);
    if (truths) truths->push_back({bg, ba});
    bg += gw * gaussian3(gyro_walk, k + 1);
    ba += aw * gaussian3(accel_walk, k + 1);
  }
  return samples;
}

}  // namespace stlio::sim
