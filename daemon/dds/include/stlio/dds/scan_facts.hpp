#pragma once
// ScanResult <-> ScanFacts: the daemon publishes what the estimator did with a scan, and the
// recorder rebuilds the result from it (with the odometry and the map delta) to write the same
// timing.csv as the offline runner.
#include "stlio/core/lio.hpp"
#include "stlio/dds/stlio_messages.hpp"

namespace stlio::dds {

ScanFacts factsOf(const ScanResult& result);
// Sets the members of `result` that ScanFacts carries (times, counts, degeneracy, message).
void restoreFacts(const ScanFacts& facts, ScanResult& result);

TrackingState trackingState(LioState state);
LioState lioState(TrackingState state);
const char* toString(TrackingState state);  // initialising, tracking, degraded, lost

}  // namespace stlio::dds
