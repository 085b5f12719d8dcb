#include "stlio/eval/map_metrics.hpp"

#include <stdexcept>

#include "stlio/eval/point_hash_grid.hpp"
#include "stlio/eval/statistics.hpp"

namespace stlio::eval {
namespace {}  // namespace

MapMetrics evaluateMap(const std::vector<Eigen::Vector3f>& gt_points,
                       const std::vector<bool>& gt_dynamic,
                       const std::vector<Eigen::Vector3f>& output_points, double radius) {
  if (gt_points.size() != gt_dynamic.size()) {
    throw std::invalid_argument("evaluateMap: one dynamic flag per ground-truth point needed");
  }
  const PointHashGrid grid(output_points, radius);
  MapMetrics m;
  m.radius = radius;
  m.output_points = output_points.size();
  m.gt_points = gt_points.size();
  for (size_t i = 0; i < gt_points.size(); ++i) {
    if (!gt_points[i].allFinite()) {
      ++m.gt_non_finite;
      continue;
    }
    const bool kept = grid.hasPointWithin(gt_points[i]);
    if (gt_dynamic[i]) {
      ++m.gt_dynamic;
      m.dynamic_removed += kept ? 0 : 1;
    } else {
      ++m.gt_static;
      m.static_kept += kept ? 1 : 0;
    }
  }
  m.sa = fraction(m.static_kept, m.gt_static);
  m.da = fraction(m.dynamic_removed, m.gt_dynamic);
  m.ha = harmonicAccuracy(m.sa, m.da);
  return m;
}

}  // namespace stlio::eval
