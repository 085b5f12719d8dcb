#pragma once
// IMU samples in SI units, and the start-up check of the accelerometer's units.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace stlio {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

struct ImuSample {
  double time = 0.0;                                              // absolute seconds
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // rad/s, body (IMU) frame
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // specific force, m/s^2
};

enum class AccelUnit { kMetersPerSecondSquared, kStandardGravity };

struct AccelUnitCheck {
  bool evaluated = false;       // false when there were too few samples or the IMU moved
  bool consistent = true;       // the static magnitude agrees with the configured unit
  double static_magnitude = 0;  // mean |accel| over the window, in the configured raw unit
  std::string message;          // human-readable verdict; empty when consistent
};

// Looks at the raw (unscaled) accelerations of the first `window_seconds` of samples. When the
// sensor was still (low spread of |a|), the mean magnitude must be ~1 for g and ~9.81 for m/s^2.
AccelUnitCheck checkAccelUnits(const std::vector<ImuSample>& raw_samples, AccelUnit configured,
                               double window_seconds = 1.0);

// Converts a raw sample in the given unit to SI.
ImuSample toSi(const ImuSample& raw, AccelUnit unit);

}  // namespace stlio
