#include "stlio/core/voxel_downsample.hpp"

#include <tsl/robin_map.h>

#include <cmath>

#include "voxel_key.hpp"

namespace stlio {

Downsampled voxelDownsample(const std::vector<Eigen::Vector3d>& points, double voxel,
                            const std::vector<uint8_t>* mask) {
  Downsampled out;
  out.represented_by.assign(points.size(), -1);
  struct Cell {
    uint32_t slot;      // index into out.kept
    double best_dist2;  // of the kept point to the voxel centre
  };
  tsl::robin_map<VoxelKey, Cell, VoxelKeyHash> cells;
  cells.reserve(points.size() / 4 + 16);
  const double inv = 1.0 / voxel;
  for (uint32_t i = 0; i < points.size(); ++i) {
    if (mask && !(*mask)[i]) continue;
    const VoxelKey key = voxelKeyOf(points[i], inv);
    const Eigen::Vector3d centre = (Eigen::Vector3d(key.x, key.y, key.z).array() + 0.5) * voxel;
    const double d2 = (points[i] - centre).squaredNorm();
    auto it = cells.find(key);
    if (it == cells.end()) {
      cells.emplace(key, Cell{static_cast<uint32_t>(out.kept.size()), d2});
      out.represented_by[i] = static_cast<int32_t>(out.kept.size());
      out.kept.push_back(i);
    } else {
      out.represented_by[i] = static_cast<int32_t>(it->second.slot);
      if (d2 < it->second.best_dist2) {  // strict: ties keep the earlier point (deterministic)
        it.value().best_dist2 = d2;
        out.kept[it->second.slot] = i;
      }
    }
  }
  return out;
}

}  // namespace stlio
