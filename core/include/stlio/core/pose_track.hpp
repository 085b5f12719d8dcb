#pragma once
// A trajectory given from outside (ground truth, a reference run): stamped body poses in the
// world, interpolated between samples (position linearly, rotation by slerp).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace stlio {

struct StampedBodyPose {
  double time = 0;  // s
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
};

class PoseTrack {
 public:
  // Throws std::invalid_argument for no poses, non-finite values, or times that do not strictly
  // increase (naming the index).
  explicit PoseTrack(std::vector<StampedBodyPose> poses);

  // The pose at t; none outside [begin(), end()] by more than `tolerance` s (clamped within it).
  std::optional<Eigen::Isometry3d> at(double t, double tolerance = 1e-6) const;
  double begin() const { return poses_.front().time; }
  double end() const { return poses_.back().time; }
  size_t size() const { return poses_.size(); }

 private:
  std::vector<StampedBodyPose> poses_;
};

}  // namespace stlio
