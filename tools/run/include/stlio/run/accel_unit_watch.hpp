#pragma once
// Start-up check of the configured accelerometer unit: collects the raw (unscaled) samples of
// the first `window` seconds and runs stlio::checkAccelUnits once on them, so that a Livox bag
// run with m/s^2 (or a g config on an m/s^2 IMU) is flagged before the estimator diverges.
#include <optional>
#include <vector>

#include "stlio/core/imu.hpp"

namespace stlio::run {

class AccelUnitWatch {
 public:
  AccelUnitWatch(AccelUnit configured, double window_seconds);
  // raw: the sample as recorded (accelerations not scaled). Returns the check's result once,
  // when the window is covered.
  std::optional<AccelUnitCheck> add(const ImuSample& raw);
  // At the end of a short recording: the check on what was collected, if not done yet.
  std::optional<AccelUnitCheck> finish();

 private:
  AccelUnit configured_;
  double window_;
  bool done_ = false;
  std::vector<ImuSample> samples_;
};

}  // namespace stlio::run
