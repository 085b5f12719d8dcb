#pragma once
// Sufficient statistics of a point set with per-point covariances. They hold everything the
// VoxelMap plane fit needs, including the first-order propagation of every point's covariance to
// the plane's (normal, center), so a voxel can be refitted in O(1) whatever its point count,
// instead of revisiting up to max_points_per_plane points on every refit.
#include <Eigen/Core>
#include <optional>

#include "stlio/core/voxel_map.hpp"

namespace stlio::voxel_map_detail {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Upper triangle of a symmetric 3x3 matrix in the order (00, 01, 02, 11, 12, 22).
Vector6d packSymmetric(const Eigen::Matrix3d& m);
Eigen::Matrix3d unpackSymmetric(const Vector6d& v);

class PlaneMoments {
 public:
  // x: the point in this set's local frame (close to the points keeps the sums well
  // conditioned); cov: its packed covariance.
  void add(const Eigen::Vector3d& x, const Vector6d& cov);
  int count() const { return n_; }
  // The plane in the local frame; std::nullopt when fewer than 3 points, when the smallest
  // scatter eigenvalue is not below planarity_threshold, or when the normal is undetermined (the
  // two smallest eigenvalues coincide: a line or a single point, where the Jacobian blows up).
  std::optional<Plane> fit(double planarity_threshold) const;

 private:
  int n_ = 0;
  Eigen::Vector3d sum_x_ = Eigen::Vector3d::Zero();
  Vector6d sum_xx_ = Vector6d::Zero();                                         // sum x x^T
  Vector6d sum_c_ = Vector6d::Zero();                                          // sum C
  Eigen::Matrix<double, 3, 6> sum_xc_ = Eigen::Matrix<double, 3, 6>::Zero();   // row a: sum x_a C
  Eigen::Matrix<double, 6, 6> sum_xxc_ = Eigen::Matrix<double, 6, 6>::Zero();  // row ab: x_a x_b C
};

}  // namespace stlio::voxel_map_detail
