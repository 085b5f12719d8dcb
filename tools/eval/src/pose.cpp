#include "stlio/eval/pose.hpp"

namespace stlio::eval {

Eigen::Isometry3d Pose::transform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.normalized().toRotationMatrix();
  t.translation() = position;
  return t;
}

}  // namespace stlio::eval
