#pragma once
// Per-point stability of a scan against the temporal window map M_t, for a given pose iterate:
// the paper's "identify stable points from the spatio-temporal normals", built to be redone at
// every IEKF iteration cheaply. A point's neighbourhood in M_t is searched once and its moments
// kept; later iterations only move the query (a rank-one term and a 4x4 eigenproblem), search
// again only when the point has moved far from where its neighbourhood was taken, and keep the
// last answer when the point has barely moved at all.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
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
  double reuse_distance = 0.01;   // m: a point moved less than this keeps its last answer
  SpatioTemporalNormalConfig normal;
  // Cells with several levels: distinct earlier frames the coarsest level needs (see classify()).
  // One is enough there: with the query it gives the displacement of a surface that moved out
  // of the finer neighbourhood within a frame (a car at 12 m/s moves 1.2 m per 10 Hz frame).
  int coarse_min_frames = 1;
  // ... and the coarsest level is used only where the next finer one has at most this many
  // frames: 0, space with no history at all near the point, which a fast object leaves (a
  // static surface seen once nearby is not evidence of motion).
  int coarse_max_fine_frames = 0;
  // Consensus within the scan (0: none): a point whose 2 x 2 x 2 cells of this edge (m) in the
  // current scan hold at least consensus_min_points points, a share >= consensus_share of them
  // unstable, is unstable too (motion along a surface is invisible to its normal).
  double consensus_cell = 1.0;
  // 0.2 (was 0.25): registration-level recall +0.6 to +2.2 points on the street walk, the crowd
  // and vehicle_street OS1-128 (which reaches 90.8 %) for +0.4 to +0.8 points of false
  // exclusions; the Avia's config keeps 0.25 (the tunnel's road: 11.0 against 8.7 %).
  double consensus_share = 0.2;
  int consensus_min_points = 4;
  // Cells: a point unstable over the window is judged again over its last `recent_seconds`
  // only (0: never), and stable if that says so: a surface that has held still lately is
  // static now, though something else passed through its neighbourhood earlier (the road
  // behind a vehicle). Steady motion shows the same |d| over any stretch of the window.
  // Off by default: in the tunnel scenario 0.35 s cuts the false exclusions from 26 to 15 % but
  // triples the error, letting traces of the truck back in.
  double recent_seconds = 0.0;
  // Cells: a point unstable over the window is judged again against the earlier frames of its
  // own surface only (0: never), and stable if that says so: per frame and cell, the window's
  // points within this distance (m, root mean square) of the plane that the current scan's
  // points around it span. What passed through the neighbourhood earlier (the rear face of a
  // vehicle over the road it uncovers) lies off that plane; a surface moving along its normal
  // leaves its earlier frames off it too, so the fit keeps too few frames to call it stable.
  // Off by default: in the tunnel scenario 0.1 cuts the false exclusions from 27 to 8 %, but the
  // road near the sensor it returns to the registration makes the along-track estimate drift
  // unless a vehicle motion prior holds it (vehicle_prior.hpp, config/platforms/vehicle.yaml),
  // and walkers lose a point of recall.
  double surface_tolerance = 0.0;
  int surface_min_points = 6;         // current-scan points a plane needs
  double surface_max_flatness = 0.1;  // smallest / middle eigenvalue of a plane, at most
};

struct StabilityCounts {
  int stable = 0, unstable = 0, unreliable = 0;
  int searches = 0;  // neighbour searches in M_t since reset()
  int fits = 0;      // 4-D fits since reset()
};

class ScanConsensus;
class ScanSurfaces;

class StabilityClassifier {
 public:
  explicit StabilityClassifier(const StabilityConfig& config = {});
  ~StabilityClassifier();
  StabilityClassifier(StabilityClassifier&&) noexcept;
  StabilityClassifier& operator=(StabilityClassifier&&) noexcept;

  // Starts a scan: its points in the body frame and their absolute times. Forgets every cached
  // neighbourhood.
  void reset(std::vector<Eigen::Vector3d> body_points, const std::vector<double>& times);
  // Classifies every point at `world_T_body` against `window` (which must not change between
  // reset() and the last classify() of a scan). Parallel; the answer does not depend on the
  // thread count.
  void classify(const TemporalWindowMap& window, const Eigen::Isometry3d& world_T_body);
  // The same against moment grids of growing cell size (at most kMaxLevels): the neighbourhood
  // is the 2 x 2 x 2 cells around the point in the finest grid where that has support (enough
  // points and frames), gathered again when the point moves into another block. Small
  // neighbourhoods mix least (a static road and the traces of the truck that just left it);
  // larger ones judge sparse surfaces, and the coarsest one objects that move farther than a
  // fine neighbourhood per frame, which leave no trace in it.
  static constexpr size_t kMaxLevels = 4;
  void classify(const std::vector<const TemporalMomentGrid*>& levels,
                const Eigen::Isometry3d& world_T_body);

  const std::vector<Stability>& stability() const { return stability_; }
  const std::vector<float>& dAbs() const { return d_abs_; }  // 0 when unreliable
  StabilityCounts counts() const;
  const StabilityConfig& config() const { return config_; }

 private:
  struct PointCache {
    NeighbourhoodMoments moments;
    Eigen::Vector3d last_query = Eigen::Vector3d::Constant(1e300);
    std::array<GridCell, kMaxLevels> cells{};  // the point's block in every level
    bool fetched = false;
    bool coarse = false;                     // the moments come from the coarsest of several levels
    uint8_t level = 0;                       // the grid they come from
    bool surface_known = false;              // `surface` computed for this scan
    std::optional<Eigen::Vector3d> surface;  // the scan's plane normal, body frame
  };
  // Fetch(cache, world) refreshes cache.moments when the neighbourhood must be searched again.
  // Recheck(index, cache, world) gives the moments to judge an unstable point again (its recent
  // frames, or its own surface's), or nullopt.
  template <class Fetch, class Recheck>
  void classifyPoint(size_t i, const Eigen::Vector3d& world, const Fetch& fetch,
                     const Recheck& recheck);
  template <class Fetch, class Recheck>
  void classifyAll(const Eigen::Isometry3d& world_T_body, const Fetch& fetch,
                   const Recheck& recheck);

  StabilityConfig config_;
  SpatioTemporalNormalConfig coarse_normal_;  // config_.normal with coarse_min_frames
  std::vector<Eigen::Vector3d> body_;
  std::vector<PointCache> cache_;
  std::vector<Stability> raw_;        // the 4-D test alone, per point
  std::vector<Stability> stability_;  // after the consensus
  std::unique_ptr<ScanConsensus> consensus_;
  std::unique_ptr<ScanSurfaces> surfaces_;
  bool surfaces_built_ = false;
  std::vector<float> d_abs_;
  std::vector<uint16_t> searches_, fits_;  // per point since reset(): counters without atomics
};

}  // namespace stlio
