#include "stlio/core/static_map.hpp"

#include <tbb/parallel_invoke.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "static_map_impl.hpp"

namespace stlio {

using static_map_detail::regionOf;
using static_map_detail::snapshotOf;

StaticMap::StaticMap(const StaticMapConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  const double ratio = config.removal_voxel / config.resolution;
  const long n = std::lround(ratio);
  if (!(config.resolution > 0) || !(std::abs(ratio - n) < 1e-6) || n < 1 || n > 4)
    throw std::invalid_argument(
        "StaticMap: removal_voxel must be 1 to 4 times the resolution, got " +
        std::to_string(config.removal_voxel) + " and " + std::to_string(config.resolution));
  if (!(config.min_spacing >= 0) || config.min_spacing > config.removal_voxel)
    throw std::invalid_argument("StaticMap: min_spacing must be in [0, removal_voxel], got " +
                                std::to_string(config.min_spacing));
  impl_->cells_per_edge = static_cast<int>(n);
  impl_->inverse_resolution = 1.0 / config.resolution;
  impl_->inverse_region = 1.0 / config.removal_voxel;
  impl_->spacing = config.min_spacing;
  impl_->window =
      std::max(1, static_cast<int>(std::ceil(config.min_spacing / config.resolution - 1e-9)));
  impl_->spacing2 = static_cast<float>(config.min_spacing * config.min_spacing);
  impl_->full_after = config.min_spacing > 0 ? config.full_after : 0;
  if (config.full_after > 255)
    throw std::invalid_argument("StaticMap: full_after must be at most 255, got " +
                                std::to_string(config.full_after));
}

StaticMap::~StaticMap() = default;
StaticMap::StaticMap(StaticMap&&) noexcept = default;
StaticMap& StaticMap::operator=(StaticMap&&) noexcept = default;

MapDelta StaticMap::update(const std::vector<Eigen::Vector3d>& static_points,
                           const std::vector<Eigen::Vector3d>& dynamic_points) {
  Impl& m = *impl_;
  MapDelta delta;
  delta.version = ++m.version;
  delta.resolution = config_.resolution;
  delta.removal_voxel = config_.removal_voxel;
  for (const Eigen::Vector3d& p : dynamic_points) {
    const std::optional<RegionKey> k = regionOf(p.cast<float>(), m.inverse_region);
    if (!k) continue;
    const VoxelKey b = Impl::blockKeyOf(*k);
    if (m.shards[Impl::shardOf(b)].dropRegion(*k, b)) delta.removed.push_back(*k);
  }
  for (Impl::Shard& s : m.shards) {
    s.offered.clear();
    s.added.clear();
  }
  // Each point to the shard of its stripe, from its region's x key alone (as regionOf has it;
  // fill() drops the points regionOf refuses).
  for (size_t i = 0; i < static_points.size(); ++i) {
    const double x =
        std::floor(double(static_cast<float>(static_points[i].x())) * m.inverse_region);
    if (!(std::abs(x) < kVoxelKeyLimit)) continue;
    const int32_t block_x = Impl::blockOf(static_cast<int32_t>(x));
    m.shards[Impl::shardOf(VoxelKey{block_x, 0, 0})].offered.push_back(static_cast<uint32_t>(i));
  }
  m.offered = &static_points;
  // Where the cap may bind, the shards are filled one after the other, checking the total; the
  // order is the same, and so is the map while the cap is not reached.
  if (m.points() + static_points.size() > config_.max_points) {
    for (int s : Impl::kFillOrder) m.fill(s, config_.max_points);
  } else {
    for (int pair = 0; pair < Impl::kShards; pair += 2)
      tbb::parallel_invoke([&] { m.fill(Impl::kFillOrder[pair], std::nullopt); },
                           [&] { m.fill(Impl::kFillOrder[pair + 1], std::nullopt); });
  }
  m.offered = nullptr;
  size_t added = 0;
  for (const Impl::Shard& s : m.shards) added += s.added.size();
  delta.added.reserve(added);
  for (int s : Impl::kFillOrder)
    delta.added.insert(delta.added.end(), m.shards[s].added.begin(), m.shards[s].added.end());
  return delta;
}

MapSnapshot StaticMap::snapshot() const {
  const Impl& m = *impl_;
  using Held = std::pair<const Impl::Shard*, const Impl::Region*>;
  std::vector<std::pair<RegionKey, Held>> regions;
  regions.reserve(m.total(&Impl::Shard::regions));
  for (const Impl::Shard& s : m.shards) {
    for (const auto& [b, block] : s.block_index) {
      const Impl::Block& blk = s.blocks[block];
      for (int i = 0; i < Impl::kBlockRegions; ++i) {
        if (blk.slots[i] == Impl::kAbsent) continue;
        const int32_t e = Impl::kBlockEdge;
        regions.emplace_back(
            RegionKey{b.x * e + i / (e * e), b.y * e + (i / e) % e, b.z * e + i % e},
            Held{&s, &s.slots[blk.slots[i]]});
      }
    }
  }
  return snapshotOf(std::move(regions), m.points(), m.version, config_.resolution,
                    config_.removal_voxel, [](const Held& h, std::vector<Eigen::Vector3f>& out) {
                      h.second->appendTo(h.first->runs, out);
                    });
}

MapSnapshot StaticMap::unorderedCopy() const {
  const Impl& m = *impl_;
  MapSnapshot s;
  s.version = m.version;
  s.resolution = config_.resolution;
  s.removal_voxel = config_.removal_voxel;
  s.points.reserve(m.points());
  // About 40 ns a point here, nearly all of it the first touch of the new buffer's pages.
  for (const Impl::Shard& shard : m.shards)
    shard.slots.forEach(  // a free slot holds no points
        [&](const Impl::Region& r) { r.appendTo(shard.runs, s.points); });
  return s;
}

uint64_t StaticMap::version() const { return impl_->version; }
size_t StaticMap::size() const { return impl_->points(); }

size_t StaticMap::refusedPoints() const { return impl_->total(&Impl::Shard::refused); }
size_t StaticMap::crowdedPoints() const { return impl_->total(&Impl::Shard::crowded_out); }
size_t StaticMap::fullRegionPoints() const { return impl_->total(&Impl::Shard::full_out); }

size_t StaticMap::memoryBytes() const {
  const Impl& m = *impl_;
  size_t bytes = 0;
  for (const Impl::Shard& s : m.shards) bytes += s.memoryBytes();
  return bytes;
}

}  // namespace stlio
