#include "scan_consensus.hpp"

namespace stlio {

void ScanConsensus::build(const std::vector<Eigen::Vector3d>& points, double cell) {
  auto& index = cell_index_;
  index.clear();  // keeps the buckets
  const double inv = 1.0 / cell;
  cell_of_.assign(points.size(), UINT32_MAX);
  for (size_t i = 0; i < points.size(); ++i) {
    const std::optional<VoxelKey> k = voxelKeyOf(points[i], inv);
    if (!k) continue;
    cell_of_[i] = index.try_emplace(*k, static_cast<uint32_t>(index.size())).first->second;
  }
  // A point's surroundings depend only on the cell its shifted position falls in, which several
  // points share: each such block is looked up once.
  auto& block_index = block_index_;
  block_index.clear();
  blocks_.clear();
  block_of_.assign(points.size(), UINT32_MAX);
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * cell);
  for (size_t i = 0; i < points.size(); ++i) {
    const std::optional<VoxelKey> base = voxelKeyOf(points[i] - half, inv);
    if (!base) continue;
    const auto [at, made] = block_index.try_emplace(*base, static_cast<uint32_t>(blocks_.size()));
    block_of_[i] = at->second;
    if (!made) continue;
    std::array<int32_t, 8>& block = blocks_.emplace_back();
    block.fill(-1);
    int n = 0;
    for (int32_t dx = 0; dx <= 1; ++dx)
      for (int32_t dy = 0; dy <= 1; ++dy)
        for (int32_t dz = 0; dz <= 1; ++dz) {
          const auto it = index.find(VoxelKey{base->x + dx, base->y + dy, base->z + dz});
          if (it != index.end()) block[n++] = static_cast<int32_t>(it->second);
        }
  }
  total_.assign(index.size(), 0);
  unstable_.assign(index.size(), 0);
}

void ScanConsensus::apply(const std::vector<Stability>& raw, double share, int min_points,
                          std::vector<Stability>& out) {
  out = raw;
  if (raw.size() != cell_of_.size()) return;  // not built for this scan: no consensus
  std::fill(total_.begin(), total_.end(), 0);
  std::fill(unstable_.begin(), unstable_.end(), 0);
  for (size_t i = 0; i < raw.size(); ++i) {
    if (cell_of_[i] == UINT32_MAX) continue;
    ++total_[cell_of_[i]];
    unstable_[cell_of_[i]] += raw[i] == Stability::kUnstable;
  }
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == Stability::kUnstable) continue;
    if (block_of_[i] == UINT32_MAX) continue;
    uint32_t total = 0, unstable = 0;
    for (int32_t c : blocks_[block_of_[i]]) {
      if (c < 0) break;
      total += total_[static_cast<size_t>(c)];
      unstable += unstable_[static_cast<size_t>(c)];
    }
    if (static_cast<int>(total) >= min_points && unstable >= share * total)
      out[i] = Stability::kUnstable;
  }
}

}  // namespace stlio
