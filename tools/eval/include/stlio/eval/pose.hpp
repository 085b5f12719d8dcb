#pragma once
// A timestamped pose of the evaluator's own: the metrics depend on Eigen only, not on any reader.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace stlio::eval {

struct Pose {
  double time = 0.0;  // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Eigen::Isometry3d transform() const;  // body pose in world: x_world = R x_body + p
};

using Trajectory = std::vector<Pose>;

}  // namespace stlio::eval
