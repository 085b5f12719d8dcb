#include "stlio/core/imu.hpp"

#include <cmath>
#include <sstream>

namespace stlio {

AccelUnitCheck checkAccelUnits(const std::vector<ImuSample>& raw_samples, AccelUnit configured,
                               double window_seconds) {
  AccelUnitCheck check;
  if (raw_samples.size() < 10) return check;
  const double t0 = raw_samples.front().time;
  double sum = 0.0, sum_sq = 0.0;
  size_t n = 0;
  for (const ImuSample& s : raw_samples) {
    if (s.time - t0 > window_seconds) break;
    const double m = s.linear_acceleration.norm();
    sum += m;
    sum_sq += m * m;
    ++n;
  }
  if (n < 10) return check;
  const double mean = sum / n;
  const double spread = std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
  check.static_magnitude = mean;
  // Walking or driving shakes |a| by far more than 5 % of its mean; then the test says nothing.
  if (mean <= 0.0 || spread > 0.05 * mean) return check;
  check.evaluated = true;
  const bool looks_like_g = std::abs(mean - 1.0) < 0.15;
  const bool looks_like_si = std::abs(mean - kStandardGravity) < 1.5;
  std::ostringstream msg;
  if (configured == AccelUnit::kMetersPerSecondSquared && looks_like_g) {
    check.consistent = false;
    msg << "IMU acceleration configured as m/s^2 but the static magnitude is " << mean
        << ", which looks like g: set the IMU acceleration unit to g";
  } else if (configured == AccelUnit::kStandardGravity && looks_like_si) {
    check.consistent = false;
    msg << "IMU acceleration configured as g but the static magnitude is " << mean
        << ", which looks like m/s^2: set the IMU acceleration unit to m/s^2";
  } else if (!looks_like_g && !looks_like_si) {
    check.consistent = false;
    msg << "IMU static acceleration magnitude " << mean
        << " is neither ~1 g nor ~9.81 m/s^2: check the IMU units and scale";
  }
  check.message = msg.str();
  return check;
}

ImuSample toSi(const ImuSample& raw, AccelUnit unit) {
  ImuSample si = raw;
  if (unit == AccelUnit::kStandardGravity) si.linear_acceleration *= kStandardGravity;
  return si;
}

}  // namespace stlio
