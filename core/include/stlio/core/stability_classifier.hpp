#pragma once
// Per-point stability of a scan against the temporal window map M_t, for a given pose iterate:
// the paper's "identify stable points from the spatio-temporal normals", built to be redone at
// every IEKF iteration cheaply. A point's neighbourhood in M_t is searched once and its moments
// kept; later iterations only move the query (a rank-one term and a 4x4 eigenproblem), search
// again only when the point has moved far from where its neighbourhood was taken, and keep the
// last answer when the point has barely moved at all.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "stlio/core/spatio_temporal_normal.hpp"
#include "stlio/core/temporal_moment_grid.hpp"
#include "stlio/core/temporal_window_map.hpp"

namespace stlio {

enum class Stability : uint8_t {
  kStable,      // reliable normal, |d| at or below the threshold
  kUnstable,    // reliable normal, |d| above it: moving
  kUnreliable,  // too little support in M_t to tell (new surface, window still filling)
};

struct StabilityConfig {
  double threshold = 0.1;  // |d|; 0.1 is the paper's 5.7 deg, about 0.1 m/s at time_scale 1
  int neighbours = 20;     // k nearest in M_t
  // The k nearest are first sought within this radius (cheap), then within normal.max_distance.
  double search_radius = 0.5;     // m
  double refetch_distance = 0.1;  // m: a point moved farther than this is searched again
  double reuse_distance = 0.002;  // m: a point moved less than this keeps its last answer
  SpatioTemporalNormalConfig normal;
};

struct StabilityCounts {
  int stable = 0, unstable = 0, unreliable = 0;
  int searches = 0;  // neighbour searches in M_t since reset()
  int fits = 0;      // 4-D fits since reset()
};

class StabilityClassifier {
 public:
  explicit StabilityClassifier(const StabilityConfig& config = {});

  // Starts a scan: its points in the body frame and their absolute times. Forgets every cached
  // neighbourhood.
  void reset(const std::vector<Eigen::Vector3d>& body_points, const std::vector<double>& times);
  // Classifies every point at `world_T_body` against `window` (which must not change between
  // reset() and the last classify() of a scan). Parallel; the answer does not depend on the
  // thread count.
  void classify(const TemporalWindowMap& window, const Eigen::Isometry3d& world_T_body);
  // The same against the moment grid: the neighbourhood is the 2 x 2 x 2 cells around the
  // point, gathered again when the point moves into another block.
  void classify(const TemporalMomentGrid& grid, const Eigen::Isometry3d& world_T_body);

  const std::vector<Stability>& stability() const { return stability_; }
  const std::vector<float>& dAbs() const { return d_abs_; }  // 0 when unreliable
  StabilityCounts counts() const;
  const StabilityConfig& config() const { return config_; }

 private:
  struct PointCache {
    NeighbourhoodMoments moments;
    Eigen::Vector3d last_query = Eigen::Vector3d::Constant(1e300);
    GridCell cell;
    bool fetched = false;
  };
  // Fetch(cache, world) refreshes cache.moments when the neighbourhood must be searched again.
  template <class Fetch>
  void classifyPoint(size_t i, const Eigen::Vector3d& world, const Fetch& fetch);
  template <class Fetch>
  void classifyAll(const Eigen::Isometry3d& world_T_body, const Fetch& fetch);

  StabilityConfig config_;
  std::vector<Eigen::Vector3d> body_;
  std::vector<double> times_;
  std::vector<PointCache> cache_;
  std::vector<Stability> stability_;
  std::vector<float> d_abs_;
  std::vector<uint16_t> searches_, fits_;  // per point since reset(): counters without atomics
};

}  // namespace stlio
