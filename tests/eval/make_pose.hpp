#pragma once
// A stamped pose in one line, for the trajectory-metric tests.
#include "stlio/eval/pose.hpp"

namespace stlio::eval::test {

inline Pose makePose(double t, const Eigen::Vector3d& p,
                     const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  Pose pose;
  pose.time = t;
  pose.position = p;
  pose.orientation = q;
  return pose;
}

}  // namespace stlio::eval::test
