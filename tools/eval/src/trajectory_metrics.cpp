#include "stlio/eval/trajectory_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "stlio/eval/alignment.hpp"

namespace stlio::eval {
namespace {

std::string timeRange(const Trajectory& poses) {
  if (poses.empty()) return "no poses";
  char buf[128];
  std::snprintf(buf, sizeof buf, "%zu poses, t = %.6f .. %.6f s", poses.size(), poses.front().time,
                poses.back().time);
  return buf;
}

[[noreturn]] void throwTooFewMatches(const Trajectory& gt, const Trajectory& est,
                                     const TrajectoryOptions& options, size_t matched) {
  char dt[32];
  std::snprintf(dt, sizeof dt, "%g", options.max_dt);
  throw TrajectoryError("only " + std::to_string(matched) + " pose(s) of " + options.est_name +
                        " (" + timeRange(est) + ") match " + options.gt_name + " (" +
                        timeRange(gt) + ") within max_dt = " + dt +
                        " s; at least 3 are needed (do both files use the same time base?)");
}

double percentOf(double value, double whole) {
  return whole > 0.0 ? value / whole * 100.0 : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

TrajectoryMetrics evaluateTrajectory(const Trajectory& gt, const Trajectory& est,
                                     const TrajectoryOptions& options) {
  const std::vector<PosePair> pairs = associateByTime(gt, est, options.max_dt);
  if (pairs.size() < 3) throwTooFewMatches(gt, est, options, pairs.size());

  TrajectoryMetrics m;
  m.gt_poses = gt.size();
  m.est_poses = est.size();
  m.matched = pairs.size();
  m.unmatched_gt = gt.size() - pairs.size();
  m.unmatched_est = est.size() - pairs.size();
  m.max_dt = options.max_dt;

  Trajectory gt_matched;
  Trajectory est_matched;
  std::vector<Eigen::Vector3d> gt_points;
  std::vector<Eigen::Vector3d> est_points;
  for (const PosePair& p : pairs) {
    gt_matched.push_back(gt[p.gt]);
    est_matched.push_back(est[p.est]);
    gt_points.push_back(gt[p.gt].position);
    est_points.push_back(est[p.est].position);
  }
  m.time_start = gt_matched.front().time;
  m.time_end = gt_matched.back().time;

  const RigidAlignment fit = alignRigid(est_points, gt_points);
  m.alignment = fit.transform;
  m.alignment_degenerate = fit.degenerate;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Vector3d aligned = m.alignment * est_points[k];
    m.times.push_back(gt_matched[k].time);
    m.gt_positions.push_back(gt_points[k]);
    m.aligned_positions.push_back(aligned);
    m.errors.push_back((gt_points[k] - aligned).norm());
  }
  m.ate = summarise(m.errors);
  m.path_length = cumulativePathLength(gt_matched).back();
  m.ate_percent = percentOf(m.ate.rmse, m.path_length);

  // End drift: the estimate expressed from its first pose, placed on the first ground-truth pose.
  const Eigen::Isometry3d origin =
      gt_matched.front().transform() * est_matched.front().transform().inverse();
  m.first_pose_alignment = origin;
  m.end_drift = (gt_points.back() - origin * est_points.back()).norm();
  m.end_drift_percent = percentOf(m.end_drift, m.path_length);

  m.rpe = relativeError(gt_matched, est_matched, options.rpe_distance);
  return m;
}

}  // namespace stlio::eval
