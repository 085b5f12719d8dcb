#include "stlio/core/pose_track.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stlio {

PoseTrack::PoseTrack(std::vector<StampedBodyPose> poses) : poses_(std::move(poses)) {
  if (poses_.empty()) throw std::invalid_argument("PoseTrack: no poses");
  for (size_t i = 0; i < poses_.size(); ++i) {
    const StampedBodyPose& p = poses_[i];
    if (!std::isfinite(p.time) || !p.world_T_body.matrix().allFinite())
      throw std::invalid_argument("PoseTrack: pose " + std::to_string(i) + " is not finite");
    if (i > 0 && !(p.time > poses_[i - 1].time))
      throw std::invalid_argument("PoseTrack: pose " + std::to_string(i) + " at " +
                                  std::to_string(p.time) + " s does not follow pose " +
                                  std::to_string(i - 1) + " in time");
  }
}

std::optional<Eigen::Isometry3d> PoseTrack::at(double t, double tolerance) const {
  if (!(t >= begin() - tolerance && t <= end() + tolerance)) return std::nullopt;
  t = std::clamp(t, begin(), end());
  const auto after =
      std::lower_bound(poses_.begin(), poses_.end(), t,
                       [](const StampedBodyPose& p, double time) { return p.time < time; });
  if (after == poses_.begin()) return after->world_T_body;
  const StampedBodyPose& b = *after;
  const StampedBodyPose& a = *(after - 1);
  const double s = (t - a.time) / (b.time - a.time);
  const Eigen::Quaterniond qa(a.world_T_body.linear()), qb(b.world_T_body.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  out.translation() = (1 - s) * a.world_T_body.translation() + s * b.world_T_body.translation();
  return out;
}

}  // namespace stlio
