#include "stlio/core/point_noise.hpp"

namespace stlio {

Eigen::Matrix3d rangeBearingCovariance(const Eigen::Vector3d& p, double range_sigma,
                                       double bearing_sigma) {
  const double range = p.norm();
  const double range_var = range_sigma * range_sigma;
  // At (almost) zero range the beam direction is meaningless while the bearing term vanishes:
  // the isotropic range variance bounds the point's noise in every direction.
  constexpr double kMinRange = 1e-9;  // m
  if (range < kMinRange) return range_var * Eigen::Matrix3d::Identity();
  // A bearing error rotates the unit direction within its tangent plane; at range r it moves the
  // point by r * bearing_sigma on both axes orthogonal to the beam.
  const Eigen::Vector3d beam = p / range;
  const double across_var = (range * bearing_sigma) * (range * bearing_sigma);
  return across_var * Eigen::Matrix3d::Identity() +
         (range_var - across_var) * beam * beam.transpose();
}

}  // namespace stlio
