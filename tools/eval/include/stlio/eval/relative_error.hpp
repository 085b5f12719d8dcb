#pragma once
// Relative pose error per travelled distance, KITTI odometry style. For every pose i of the
// (associated) ground truth, j is the first later pose whose ground-truth path length from i is
// at least `distance`; the error of the relative motion is E = (est_i^-1 est_j)^-1 (gt_i^-1 gt_j).
// Translational error = |t(E)| / L * 100 (%), rotational = angle(R(E)) / L (deg/m), with L the
// ground-truth path length of that segment (KITTI divides by the nominal length instead; L is at
// least the nominal length and the difference vanishes for dense poses).
// Global alignment does not change the relative motions, so the raw estimate is used.
#include <vector>

#include "stlio/eval/pose.hpp"
#include "stlio/eval/statistics.hpp"

namespace stlio::eval {

struct RelativeError {
  double distance = 0.0;  // nominal segment length, m
  size_t segments = 0;    // 0 when the path is shorter than `distance`
  ErrorStats translation_percent;
  ErrorStats rotation_deg_per_m;
};

// gt and est are associated pose by pose (same size). Throws std::invalid_argument for distance
// <= 0 or different sizes.
RelativeError relativeError(const Trajectory& gt, const Trajectory& est, double distance);

// Cumulative path length of the positions: out[0] = 0, out[k] = out[k-1] + |p_k - p_{k-1}|.
std::vector<double> cumulativePathLength(const Trajectory& poses);

}  // namespace stlio::eval
