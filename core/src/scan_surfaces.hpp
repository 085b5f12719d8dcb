#pragma once
// The local surface of every point of the current scan, from that scan alone: the plane of the
// scan's points in the 2 x 2 x 2 cells around it. Kept in a fixed frame (the body frame), so one
// build serves every pose iterate; a world normal is the body one rotated.
//
// The classifier asks it which of a point's earlier neighbours lie on the point's own surface
// (see StabilityConfig::surface_tolerance): something that passed through the neighbourhood
// earlier (a vehicle's rear face over the road it uncovers) is off that surface.
#include <tsl/robin_map.h>

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "voxel_key.hpp"

namespace stlio {

class ScanSurfaces {
 public:
  // Indexes the scan's points on a grid of `cell` (m): count, sum and sum of outer products per
  // cell, about the cell's centre.
  void build(const std::vector<Eigen::Vector3d>& points, double cell);
  // The unit normal of the scan's points in the 2 x 2 x 2 cells around p, when they are at least
  // `min_points` and planar (the smallest eigenvalue at most `max_flatness` times the middle
  // one); nullopt otherwise. Thread-safe (read-only).
  std::optional<Eigen::Vector3d> normalAt(const Eigen::Vector3d& p, int min_points,
                                          double max_flatness) const;

 private:
  struct CellMoments {
    double count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  };
  double cell_ = 1.0, inverse_cell_ = 1.0;
  std::vector<CellMoments> cells_;
  tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> index_;  // kept: every scan reuses its buckets
};

}  // namespace stlio
