#include "stlio/run/accel_unit_watch.hpp"

namespace stlio::run {

AccelUnitWatch::AccelUnitWatch(AccelUnit configured, double window_seconds)
    : configured_(configured), window_(window_seconds) {}

std::optional<AccelUnitCheck> AccelUnitWatch::add(const ImuSample& raw) {
  if (done_) return std::nullopt;
  samples_.push_back(raw);
  if (raw.time - samples_.front().time < window_) return std::nullopt;
  return finish();
}

std::optional<AccelUnitCheck> AccelUnitWatch::finish() {
  if (done_) return std::nullopt;
  done_ = true;
  AccelUnitCheck check = checkAccelUnits(samples_, configured_, window_);
  samples_.clear();
  samples_.shrink_to_fit();
  return check;
}

}  // namespace stlio::run
