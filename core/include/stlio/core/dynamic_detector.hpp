#pragma once
// The registration-level dynamic detection of one scan: the temporal window map M_t (or its
// moment grids) and the 4-D stability classifier around it. A scan is begun with its downsampled
// body points, classified at one or more poses (every IEKF iterate in joint mode, or a given
// ground-truth pose), then committed to M_t at its final pose. Used by Lio and PosedMapping.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "stlio/core/stability_classifier.hpp"
#include "stlio/core/temporal_moment_grid.hpp"
#include "stlio/core/temporal_window_map.hpp"

namespace stlio {

// How moving objects are kept out of the registration (the paper's ablation):
//   off        every point gives residuals and enters the map (a static-world LIO);
//   sequential stability is classified once with the propagated prior pose, then registration;
//   joint      stability is re-classified with each pose iterate inside the IEKF loop (the paper).
enum class DynamicMode { kOff, kSequential, kJoint };
const char* toString(DynamicMode mode);

// Where a point's spatio-temporal neighbourhood comes from:
//   cells    the window points in the 2 x 2 x 2 grid cells around it, from per-cell moments
//            (constant cost per point: the default);
//   nearest  its k nearest window points within a distance gate (the paper's kNN).
enum class Neighbourhood { kCells, kNearest };
const char* toString(Neighbourhood n);

struct DynamicConfig {
  DynamicMode mode = DynamicMode::kJoint;
  // joint: classify in the first N iterations, then keep the last answer; 0 = every iteration.
  int classify_iterations = 0;
  // UNRELIABLE points (too little history to tell) give residuals: they are mostly static
  // surfaces seen anew, and the degenerate tunnel needs them (ATE 0.31-0.36 % of the path over
  // three seeds with them, 0.43-1.43 % without). DESIGN.md's label text ("not used for
  // registration") holds only with false; the issue-4 note records the change.
  bool register_unreliable = true;
  // UNRELIABLE points enter the long-term map M_v: new surfaces have to, or it never grows.
  bool map_unreliable = true;
  Neighbourhood neighbourhood = Neighbourhood::kCells;
  // M_t: the last window_seconds of downsampled scans (window.window_seconds is used by both
  // neighbourhoods; the rest of `window` by nearest, grid_cells by cells).
  TemporalWindowMapConfig window;
  // m, cell edges of the moment grids, finest first (1 to 4): a neighbourhood is a cube of twice
  // the edge of the finest grid where it has support (see StabilityClassifier).
  std::vector<double> grid_cells = {0.5, 2.0};
  StabilityConfig stability;
};

// Whether a point of this stability enters the long-term map M_v (Lio's, and PosedMapping's copy).
inline bool entersLongTermMap(Stability s, const DynamicConfig& config) {
  return s == Stability::kStable || (s == Stability::kUnreliable && config.map_unreliable);
}

class DynamicDetector {
 public:
  explicit DynamicDetector(const DynamicConfig& config);
  // grid_levels_ points into grids_: a copy would point into the original.
  DynamicDetector(const DynamicDetector&) = delete;
  DynamicDetector& operator=(const DynamicDetector&) = delete;

  // A new scan: M_t drops what is older than end_time - window; `body` are the scan's
  // downsampled points (body frame at scan end), `times` their absolute times (s).
  void begin(double end_time, std::vector<Eigen::Vector3d> body, std::vector<double> times);
  // Classifies every point of the scan at this pose against M_t.
  void classify(const Eigen::Isometry3d& world_T_body);
  const std::vector<Stability>& stability() const { return classifier_.stability(); }
  StabilityCounts counts() const { return classifier_.counts(); }
  // After convergence: the whole scan (moving points included: they are what motion is seen
  // by) enters M_t at these world positions, one per point of begin().
  void commit(const std::vector<Eigen::Vector3d>& world_points);
  // Heap held by M_t (its point window and moment grids), an estimate from capacities.
  size_t memoryBytes() const;

 private:
  DynamicConfig config_;
  TemporalWindowMap window_;
  std::vector<TemporalMomentGrid> grids_;  // finest first
  std::vector<const TemporalMomentGrid*> grid_levels_;
  StabilityClassifier classifier_;
  double end_time_ = 0;
  std::vector<double> times_;
  double last_frame_time_;  // of M_t
};

}  // namespace stlio
