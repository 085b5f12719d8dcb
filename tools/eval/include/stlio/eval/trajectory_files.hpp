#pragma once
// Trajectory metrics from two TUM files (`t x y z qx qy qz qw`).
#include <string>

#include "stlio/eval/trajectory_metrics.hpp"

namespace stlio::eval {

// Reads both files (std::runtime_error naming file and line when malformed) and evaluates them;
// options.gt_name / est_name are replaced by the paths.
TrajectoryMetrics evaluateTrajectoryFiles(const std::string& gt_tum, const std::string& est_tum,
                                          TrajectoryOptions options);

}  // namespace stlio::eval
