#pragma once
// sensor_msgs/Imu (plain mirror) to the core's IMU sample, in SI units.
#include "stlio/core/imu.hpp"
#include "stlio/io/messages.hpp"

namespace stlio::io {

// Time = header stamp; accelerations scaled to m/s^2 when the recording's unit is g.
inline ImuSample toImuSample(const ImuMessage& msg, AccelUnit unit) {
  ImuSample raw;
  raw.time = msg.header.stamp_ns * 1e-9;
  raw.angular_velocity = msg.angular_velocity;
  raw.linear_acceleration = msg.linear_acceleration;
  return toSi(raw, unit);
}

}  // namespace stlio::io
