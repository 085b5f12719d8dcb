#pragma once
// Absolute trajectory error as `evo_ape tum gt est --align` computes it, plus drift figures.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "stlio/eval/association.hpp"
#include "stlio/eval/pose.hpp"
#include "stlio/eval/relative_error.hpp"
#include "stlio/eval/statistics.hpp"

namespace stlio::eval {

struct TrajectoryOptions {
  double max_dt = 0.01;                  // s, association tolerance
  double rpe_distance = 10.0;            // m, segment length of the relative error
  std::string gt_name = "ground truth";  // used in error messages
  std::string est_name = "estimate";
};

// Raised when fewer than 3 poses match; the message names both trajectories and time ranges.
class TrajectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrajectoryMetrics {
  size_t gt_poses = 0;
  size_t est_poses = 0;
  size_t matched = 0;
  size_t unmatched_gt = 0;
  size_t unmatched_est = 0;
  double max_dt = 0.0;
  double time_start = 0.0;  // ground-truth time of the first / last matched pose
  double time_end = 0.0;

  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();  // est -> gt (Umeyama, no scale)
  bool alignment_degenerate = false;  // matched positions collinear: see RigidAlignment
  ErrorStats ate;                     // m, position error after alignment
  double path_length = 0.0;           // m, ground truth over the matched poses
  double ate_percent = 0.0;           // ATE RMSE / path length * 100 (NaN for a zero-length path)
  // est -> gt placing the first matched estimate on its ground truth: defined also for straight
  // paths (where Umeyama leaves the roll about the line open), the frame the runner's map is in.
  Eigen::Isometry3d first_pose_alignment = Eigen::Isometry3d::Identity();
  double end_drift = 0.0;  // m, final position error with only the first poses aligned
  double end_drift_percent = 0.0;
  RelativeError rpe;

  // Per matched pose, for plots: gt time, gt position, aligned estimate position, error.
  std::vector<double> times;
  std::vector<Eigen::Vector3d> gt_positions;
  std::vector<Eigen::Vector3d> aligned_positions;
  std::vector<double> errors;
};

// Throws TrajectoryError for fewer than 3 matches, std::invalid_argument for bad options or
// unordered times.
TrajectoryMetrics evaluateTrajectory(const Trajectory& gt, const Trajectory& est,
                                     const TrajectoryOptions& options);

}  // namespace stlio::eval
