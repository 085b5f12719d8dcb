#pragma once
// Least-squares rigid alignment (Umeyama 1991, no scale): the rotation R and translation t that
// minimise sum |dst_i - (R src_i + t)|^2, with the reflection case handled (det R = +1).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace stlio::eval {

struct RigidAlignment {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // src -> dst
  // The cross-covariance has rank < 2 (all points on a line or one point): the rotation about
  // that line is not determined. The residual is still the least-squares minimum, so the ATE is
  // well defined; evo refuses such input ("Degenerate covariance rank"), we warn instead.
  bool degenerate = false;
};

// src and dst have the same size, at least 1 point. Throws std::invalid_argument otherwise.
RigidAlignment alignRigid(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& dst);

}  // namespace stlio::eval
