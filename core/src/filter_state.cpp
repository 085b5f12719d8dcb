#include "stlio/core/filter_state.hpp"

namespace stlio {

FilterState FilterState::plus(const Vector18d& d) const {
  FilterState s = *this;
  s.rotation = rotation * expSo3(d.segment<3>(err::kRot));
  s.position += d.segment<3>(err::kPos);
  s.velocity += d.segment<3>(err::kVel);
  s.gyro_bias += d.segment<3>(err::kGyroBias);
  s.accel_bias += d.segment<3>(err::kAccelBias);
  s.gravity += d.segment<3>(err::kGravity);
  return s;
}

Vector18d FilterState::minus(const FilterState& o) const {
  Vector18d d;
  d.segment<3>(err::kRot) = logSo3(o.rotation.transpose() * rotation);
  d.segment<3>(err::kPos) = position - o.position;
  d.segment<3>(err::kVel) = velocity - o.velocity;
  d.segment<3>(err::kGyroBias) = gyro_bias - o.gyro_bias;
  d.segment<3>(err::kAccelBias) = accel_bias - o.accel_bias;
  d.segment<3>(err::kGravity) = gravity - o.gravity;
  return d;
}

}  // namespace stlio
