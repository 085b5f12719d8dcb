#pragma once
// Measurement covariance of a LiDAR point from its range and bearing noise (VoxelMap's model):
// sigma_r along the beam, sigma_b (rad) across it, scaled by the range.
#include <Eigen/Core>

namespace stlio {

// p: the point in the LiDAR frame (the beam runs from the origin to p).
Eigen::Matrix3d rangeBearingCovariance(const Eigen::Vector3d& p, double range_sigma,
                                       double bearing_sigma);

}  // namespace stlio
