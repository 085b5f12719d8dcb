#pragma once
// Static-map metrics per the benchmark protocol (reference/NOTES.md, Zhang et al. 2023): a
// ground-truth point is kept when the output map has a point within `radius` (inclusive), else
// removed. SA = static kept / static, DA = dynamic removed / dynamic, HA = 2 SA DA / (SA + DA).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stlio::eval {

struct MapMetrics {
  double radius = 0.0;
  bool aligned = false;            // the output was moved into the ground truth's frame first
  std::string alignment = "none";  // how: umeyama, first_pose (straight path) or none
  size_t output_points = 0;
  size_t gt_points = 0;
  size_t gt_non_finite = 0;  // skipped
  size_t gt_static = 0;
  size_t gt_dynamic = 0;
  size_t static_kept = 0;
  size_t dynamic_removed = 0;
  double sa = 0.0;  // NaN when there are no points of that class
  double da = 0.0;
  double ha = 0.0;
};

// gt_dynamic[i] tells whether gt_points[i] is dynamic (same size, std::invalid_argument otherwise).
MapMetrics evaluateMap(const std::vector<Eigen::Vector3f>& gt_points,
                       const std::vector<bool>& gt_dynamic,
                       const std::vector<Eigen::Vector3f>& output_points, double radius);

}  // namespace stlio::eval
