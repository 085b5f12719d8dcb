#include "stlio/core/strapdown.hpp"

namespace stlio {

void integrate(NavState& s, const ImuSample& a, const ImuSample& b, const ImuBiases& biases,
               const Eigen::Vector3d& gravity) {
  const double dt = b.time - a.time;
  if (dt <= 0) return;
  const Eigen::Vector3d w = 0.5 * (a.angular_velocity + b.angular_velocity) - biases.gyro;
  const Eigen::Matrix3d R_next = s.world_R_body * expSo3(w * dt);
  const Eigen::Vector3d acc = 0.5 * (s.world_R_body * (a.linear_acceleration - biases.accel) +
                                     R_next * (b.linear_acceleration - biases.accel)) +
                              gravity;
  s.position += s.velocity * dt + 0.5 * acc * dt * dt;
  s.velocity += acc * dt;
  s.world_R_body = R_next;
  s.time = b.time;
}

}  // namespace stlio
