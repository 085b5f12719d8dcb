#include "stlio/eval/trajectory_files.hpp"

#include "stlio/io/tum.hpp"

namespace stlio::eval {
namespace {

Trajectory toTrajectory(const std::vector<io::StampedPose>& poses) {
  Trajectory out;
  out.reserve(poses.size());
  for (const io::StampedPose& p : poses) {
    Pose pose;
    pose.time = p.time;
    pose.position = p.position;
    pose.orientation = p.orientation;
    out.push_back(pose);
  }
  return out;
}

}  // namespace

TrajectoryMetrics evaluateTrajectoryFiles(const std::string& gt_tum, const std::string& est_tum,
                                          TrajectoryOptions options) {
  const Trajectory gt = toTrajectory(io::readTum(gt_tum));
  const Trajectory est = toTrajectory(io::readTum(est_tum));
  options.gt_name = gt_tum;
  options.est_name = est_tum;
  try {
    return evaluateTrajectory(gt, est, options);
  } catch (const std::invalid_argument& e) {
    // Unordered times: say which pair of files.
    throw std::runtime_error(std::string(e.what()) + " (" + gt_tum + ", " + est_tum + ")");
  }
}

}  // namespace stlio::eval
