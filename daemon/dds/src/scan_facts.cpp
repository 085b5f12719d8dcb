#include "stlio/dds/scan_facts.hpp"

namespace stlio::dds {
namespace {

// One list of (facts member, result member) pairs serves both directions.
#define STLIO_FACT_PAIRS(X)                                                                       \
  X(propagate_ms, times.propagate)                                                                \
  X(undistort_ms, times.undistort)                                                                \
  X(downsample_ms, times.downsample)                                                              \
  X(stability_ms, times.stability)                                                                \
  X(registration_ms, times.registration)                                                          \
  X(map_update_ms, times.map_update) X(mapping_ms, times.mapping) X(total_ms, times.total)        \
      X(downsampled_points, downsampled_points) X(matched_points, matched_points)                 \
          X(iterations, iterations) X(degeneracy_rotation, degeneracy_rotation) X(                \
              degeneracy_position, degeneracy_position) X(condition_rotation, condition_rotation) \
              X(condition_position, condition_position) X(stable, stability.stable)               \
                  X(unstable, stability.unstable) X(unreliable, stability.unreliable)             \
                      X(searches, stability.searches) X(fits, stability.fits)                     \
                          X(clusters, mapping.clusters) X(dynamic_clusters, mapping.dynamic)      \
                              X(false_positive_clusters, mapping.false_positive)                  \
                                  X(small_clusters, mapping.too_small)                            \
                                      X(outlier_clusters, mapping.outliers)                       \
                                          X(noise_points, mapping.noise_points)                   \
                                              X(grown_points, mapping.grown_points)               \
                                                  X(long_term_points, mapping.long_term_points)   \
                                                      X(map_points, mapping.map_points)

template <class To, class From>
To as(From value) {
  return static_cast<To>(value);
}

}  // namespace

ScanFacts factsOf(const ScanResult& r) {
  ScanFacts f;
  f.pose_time = r.has_pose ? r.time : 0.0;
#define STLIO_TO_FACT(fact, member) f.fact = as<decltype(f.fact)>(r.member);
  STLIO_FACT_PAIRS(STLIO_TO_FACT)
#undef STLIO_TO_FACT
  f.message = r.message;
  return f;
}

void restoreFacts(const ScanFacts& f, ScanResult& r) {
  r.time = f.pose_time;
#define STLIO_FROM_FACT(fact, member) r.member = as<decltype(r.member)>(f.fact);
  STLIO_FACT_PAIRS(STLIO_FROM_FACT)
#undef STLIO_FROM_FACT
  r.message = f.message;
}

TrackingState trackingState(LioState s) {
  switch (s) {
    case LioState::kInitialising:
      return TrackingState::kInitialising;
    case LioState::kTracking:
      return TrackingState::kTracking;
    case LioState::kDegraded:
      return TrackingState::kDegraded;
    case LioState::kLost:
      return TrackingState::kLost;
  }
  return TrackingState::kLost;
}

LioState lioState(TrackingState s) {
  switch (s) {
    case TrackingState::kInitialising:
      return LioState::kInitialising;
    case TrackingState::kTracking:
      return LioState::kTracking;
    case TrackingState::kDegraded:
      return LioState::kDegraded;
    case TrackingState::kLost:
      return LioState::kLost;
  }
  return LioState::kLost;
}

const char* toString(TrackingState s) {
  switch (s) {
    case TrackingState::kInitialising:
      return "initialising";
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kDegraded:
      return "degraded";
    case TrackingState::kLost:
      return "lost";
  }
  return "lost";
}

}  // namespace stlio::dds
