#include "stlio/eval/map_files.hpp"

#include <stdexcept>

#include "stlio/io/pcd.hpp"

namespace stlio::eval {

MapMetrics evaluateMapFiles(const std::string& output_pcd, const std::string& gt_pcd, double radius,
                            const Eigen::Isometry3d* output_to_gt) {
  const io::PcdCloud gt = io::readPcd(gt_pcd);
  if (!gt.has_intensity) {
    throw std::runtime_error(gt_pcd + " has no intensity field (0 static, 1 dynamic expected)");
  }
  std::vector<Eigen::Vector3f> gt_points;
  std::vector<bool> gt_dynamic;
  gt_points.reserve(gt.points.size());
  gt_dynamic.reserve(gt.points.size());
  for (size_t i = 0; i < gt.points.size(); ++i) {
    const io::PcdPoint& p = gt.points[i];
    if (p.intensity != 0.f && p.intensity != 1.f) {
      throw std::runtime_error(gt_pcd + ", point " + std::to_string(i) + ": intensity " +
                               std::to_string(p.intensity) + " (expected 0 static, 1 dynamic)");
    }
    gt_points.emplace_back(p.x, p.y, p.z);
    gt_dynamic.push_back(p.intensity == 1.f);
  }

  const io::PcdCloud map = io::readPcd(output_pcd);
  std::vector<Eigen::Vector3f> map_points;
  map_points.reserve(map.points.size());
  for (const io::PcdPoint& p : map.points) {
    const Eigen::Vector3d q(p.x, p.y, p.z);
    map_points.push_back((output_to_gt ? *output_to_gt * q : q).cast<float>());
  }
  MapMetrics m = evaluateMap(gt_points, gt_dynamic, map_points, radius);
  m.aligned = output_to_gt != nullptr;
  return m;
}

}  // namespace stlio::eval
