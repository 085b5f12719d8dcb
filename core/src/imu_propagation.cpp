#include "stlio/core/imu_propagation.hpp"

#include <algorithm>

namespace stlio {

MotionSegment propagate(FilterState& s, const ImuSample& a, const ImuSample& b,
                        const ImuNoise& noise, double until) {
  const double start = std::max(s.time, a.time);
  const double end = std::min(b.time, until);
  const double dt = end - start;
  MotionSegment seg;
  seg.time = s.time;
  seg.rotation = s.rotation;
  seg.position = s.position;
  seg.velocity = s.velocity;
  const Eigen::Vector3d w = 0.5 * (a.angular_velocity + b.angular_velocity) - s.gyro_bias;
  const Eigen::Vector3d f = 0.5 * (a.linear_acceleration + b.linear_acceleration) - s.accel_bias;
  seg.angular_velocity = w;
  seg.acceleration = s.rotation * f + s.gravity;
  if (dt <= 0) return seg;

  // Error-state transition (right perturbation of the rotation), first order in dt.
  Matrix18d F = Matrix18d::Identity();
  F.block<3, 3>(err::kRot, err::kRot) = expSo3(-w * dt);
  F.block<3, 3>(err::kRot, err::kGyroBias) = -Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(err::kPos, err::kVel) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(err::kVel, err::kRot) = -s.rotation * skew(f) * dt;
  F.block<3, 3>(err::kVel, err::kAccelBias) = -s.rotation * dt;
  F.block<3, 3>(err::kVel, err::kGravity) = Eigen::Matrix3d::Identity() * dt;
  Matrix18d Q = Matrix18d::Zero();
  const auto I = Eigen::Matrix3d::Identity();
  Q.block<3, 3>(err::kRot, err::kRot) = noise.gyro * noise.gyro * dt * I;
  Q.block<3, 3>(err::kVel, err::kVel) = noise.accel * noise.accel * dt * I;
  Q.block<3, 3>(err::kGyroBias, err::kGyroBias) =
      noise.gyro_bias_walk * noise.gyro_bias_walk * dt * I;
  Q.block<3, 3>(err::kAccelBias, err::kAccelBias) =
      noise.accel_bias_walk * noise.accel_bias_walk * dt * I;
  s.cov = F * s.cov * F.transpose() + Q;

  s.position += s.velocity * dt + 0.5 * seg.acceleration * dt * dt;
  s.velocity += seg.acceleration * dt;
  s.rotation = s.rotation * expSo3(w * dt);
  s.time = end;
  return seg;
}

void poseAt(const MotionSegment& seg, double t, Eigen::Matrix3d* rotation,
            Eigen::Vector3d* position) {
  const double tau = t - seg.time;
  *rotation = seg.rotation * expSo3(seg.angular_velocity * tau);
  *position = seg.position + seg.velocity * tau + 0.5 * seg.acceleration * tau * tau;
}

}  // namespace stlio
