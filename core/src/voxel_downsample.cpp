#include "stlio/core/voxel_downsample.hpp"

#include <tsl/robin_map.h>

#include "voxel_key.hpp"

namespace stlio {

struct VoxelDownsampler::Table {
  struct Cell {
    uint32_t slot;      // index into Downsampled::kept
    double best_dist2;  // of the kept point to the voxel centre
  };
  tsl::robin_map<VoxelKey, Cell, VoxelKeyHash> cells;
};

VoxelDownsampler::VoxelDownsampler() : table_(std::make_unique<Table>()) {}
VoxelDownsampler::~VoxelDownsampler() = default;
VoxelDownsampler::VoxelDownsampler(VoxelDownsampler&&) noexcept = default;
VoxelDownsampler& VoxelDownsampler::operator=(VoxelDownsampler&&) noexcept = default;

Downsampled VoxelDownsampler::run(const std::vector<Eigen::Vector3d>& points, double voxel,
                                  const std::vector<uint8_t>* mask) {
  Downsampled out;
  out.represented_by.assign(points.size(), -1);
  auto& cells = table_->cells;
  cells.clear();  // keeps the buckets
  const double inv = 1.0 / voxel;
  for (uint32_t i = 0; i < points.size(); ++i) {
    if (mask && !(*mask)[i]) continue;
    const std::optional<VoxelKey> key = voxelKeyOf(points[i], inv);
    if (!key) continue;
    const Eigen::Vector3d centre = (Eigen::Vector3d(key->x, key->y, key->z).array() + 0.5) * voxel;
    const double d2 = (points[i] - centre).squaredNorm();
    const auto [it, fresh] = cells.try_emplace(*key, Table::Cell{uint32_t(out.kept.size()), d2});
    if (fresh) {
      out.represented_by[i] = static_cast<int32_t>(out.kept.size());
      out.kept.push_back(i);
      continue;
    }
    out.represented_by[i] = static_cast<int32_t>(it->second.slot);
    if (d2 < it->second.best_dist2) {  // strict: ties keep the earlier point (deterministic)
      it.value().best_dist2 = d2;
      out.kept[it->second.slot] = i;
    }
  }
  return out;
}

Downsampled voxelDownsample(const std::vector<Eigen::Vector3d>& points, double voxel,
                            const std::vector<uint8_t>* mask) {
  return VoxelDownsampler().run(points, voxel, mask);
}

}  // namespace stlio
