#pragma once
// Static-map metrics from files: the output static_map.pcd against the benchmark's gt_cloud.pcd
// (intensity 0 static, 1 dynamic).
#include <Eigen/Geometry>
#include <string>

#include "stlio/eval/map_metrics.hpp"

namespace stlio::eval {

// Throws std::runtime_error naming the file: unreadable PCD, no intensity field in the ground
// truth, an intensity other than 0 or 1.
// `output_to_gt`, when given, moves the output map into the ground truth's frame first.
MapMetrics evaluateMapFiles(const std::string& output_pcd, const std::string& gt_pcd, double radius,
                            const Eigen::Isometry3d* output_to_gt = nullptr);

}  // namespace stlio::eval
