#pragma once
// The temporal sliding-window map M_t kept as moments: a hash grid whose cells hold, for the last
// `window_seconds` of frames, the count, sum and sum of outer products of their points' (x, y, z,
// t). A neighbourhood is the block of 2 x 2 x 2 cells whose centres surround the query (a cube of
// two cells' edge, the query within a quarter of it from its centre), so its 4-D covariance is
// a sum of 8 cell aggregates instead of a k-nearest search and a pass over the points: the
// spatio-temporal classification then costs the same whatever the window holds.
//
// Frames expire whole, oldest first (the window is counted in seconds, not frames). Each frame's
// share of a cell is kept so that expiry subtracts exactly what insertion added; aggregates are
// rebuilt from those shares when their reference time grows old, so nothing drifts over hours.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "stlio/core/spatio_temporal_normal.hpp"

namespace stlio {

struct TemporalMomentGridConfig {
  double window_seconds = 1.5;  // frames with frame_time < now - window_seconds expire
  double cell_size = 0.5;       // m: a neighbourhood is a cube of twice this edge
};

struct GridCell {
  int32_t x = 0, y = 0, z = 0;
  bool operator==(const GridCell& o) const { return x == o.x && y == o.y && z == o.z; }
};

class TemporalMomentGrid {
 public:
  // Throws std::invalid_argument on a non-positive window or cell size.
  explicit TemporalMomentGrid(const TemporalMomentGridConfig& config = {});
  ~TemporalMomentGrid();
  TemporalMomentGrid(TemporalMomentGrid&&) noexcept;
  TemporalMomentGrid& operator=(TemporalMomentGrid&&) noexcept;

  // Appends one frame; non-finite points are skipped. Frames come in non-decreasing frame_time
  // (throws std::invalid_argument otherwise, or when the vectors differ in size).
  void insertFrame(double frame_time, const std::vector<Eigen::Vector3d>& world_points,
                   const std::vector<double>& point_times);
  void expire(double now);  // drops every frame with frame_time < now - window_seconds

  // The block of p's neighbourhood (its lowest cell); nullopt for non-finite or huge p.
  std::optional<GridCell> cellOf(const Eigen::Vector3d& p) const;
  // The moments of every window point in the 2 x 2 x 2 cells around q, in the form
  // normalWithQuery() takes (origin q, time relative to query_time, scaled by time_scale).
  // `frames` counts distinct frames up to 64; beyond, frames alias and are under-counted, which
  // only makes points look less supported.
  // With `since`, only the frames of frame_time >= since count (summed frame by frame: slower).
  NeighbourhoodMoments moments(const Eigen::Vector3d& q, double query_time, double time_scale,
                               double since = -std::numeric_limits<double>::infinity()) const;

  // The same, frame by frame, over the frames' shares of the block whose points lie on the plane
  // through q of unit `normal`: within `tolerance` (m) of it, root mean square per share.
  NeighbourhoodMoments momentsOnSurface(const Eigen::Vector3d& q, double query_time,
                                        double time_scale, const Eigen::Vector3d& normal,
                                        double tolerance) const;

  size_t pointCount() const;
  size_t frameCount() const;
  size_t cellCount() const;
  // Bytes the grid holds (its containers' capacities; allocator overhead not counted). Follows
  // what the window holds: a busy past (the sensor standing still, a crowd) is given back.
  size_t memoryBytes() const;
  const TemporalMomentGridConfig& config() const { return config_; }

 private:
  void popOldestFrame();
  template <class Keep>
  NeighbourhoodMoments gather(const Eigen::Vector3d& q, double query_time, double time_scale,
                              bool per_frame, const Keep& keep) const;
  struct Impl;
  TemporalMomentGridConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
