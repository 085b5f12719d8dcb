// How a scan's points are placed in the static map: the spacing search and the fill.
#include <algorithm>
#include <cmath>

#include "static_map_impl.hpp"

namespace stlio {

using static_map_detail::regionOf;

bool StaticMap::Impl::crowded(const Eigen::Vector3f& p, const std::array<int64_t, 3>& g,
                              const Shard& shard, const Region* own, RegionCache& recent) const {
  if (!(spacing > 0)) return false;
  const int64_t n = cells_per_edge;
  const auto regionOfCell = [n](int64_t c) { return floorDiv(c, n); };
  // Whether region r, at region coordinates (rx, ry, rz), holds a point within spacing of p.
  const auto near = [&](const Eigen::Vector3f& q) { return (q - p).squaredNorm() < spacing2; };
  const auto holdsNear = [&](const Shard& s, const Region& r, int64_t rx, int64_t ry, int64_t rz) {
    // The window's cells inside this region, as a mask of its cell bits.
    const int64_t base[3] = {rx * n, ry * n, rz * n};
    int from[3], to[3];  // within the region: 0 .. n - 1
    for (int a = 0; a < 3; ++a) {
      from[a] = static_cast<int>(std::max<int64_t>(g[a] - window - base[a], 0));
      to[a] = static_cast<int>(std::min<int64_t>(g[a] + window - base[a], n - 1));
    }
    const uint64_t row = (uint64_t{1} << (to[2] - from[2] + 1)) - 1;
    uint64_t mask = 0;
    for (int x = from[0]; x <= to[0]; ++x)
      for (int y = from[1]; y <= to[1]; ++y) mask |= row << ((x * n + y) * n + from[2]);
    return (r.cells & mask) && r.anyPoint(s.runs, near);
  };
  const int64_t home[3] = {regionOfCell(g[0]), regionOfCell(g[1]), regionOfCell(g[2])};
  if (own && holdsNear(shard, *own, home[0], home[1], home[2])) return true;
  std::array<int64_t, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = regionOfCell(g[a] - window);
    hi[a] = regionOfCell(g[a] + window);
  }
  for (int64_t rx = lo[0]; rx <= hi[0]; ++rx)
    for (int64_t ry = lo[1]; ry <= hi[1]; ++ry)
      for (int64_t rz = lo[2]; rz <= hi[2]; ++rz) {
        if (rx == home[0] && ry == home[1] && rz == home[2]) continue;
        const RegionKey key{static_cast<int32_t>(rx), static_cast<int32_t>(ry),
                            static_cast<int32_t>(rz)};
        const auto [s, r] = regionAt(key, recent);
        if (r && holdsNear(*s, *r, rx, ry, rz)) return true;
      }
  return false;
}

void StaticMap::Impl::fill(int s, std::optional<size_t> cap) {
  constexpr size_t kBlockAhead = 16, kRegionAhead = 8;
  Shard& shard = shards[s];
  const int n = cells_per_edge;
  RegionCache recent;  // made after the removals: every block it learns stays valid
  std::vector<Offer>& plan = shard.plan;
  plan.clear();
  for (const uint32_t i : shard.offered) {
    const Eigen::Vector3f f = (*offered)[i].cast<float>();
    if (const std::optional<RegionKey> k = regionOf(f, inverse_region))
      plan.push_back(Offer{f, *k, kAbsent});
  }
  // The first points' blocks, which the loop's block stage does not reach.
  for (size_t j = 0; j < std::min(kBlockAhead, plan.size()); ++j)
    plan[j].block = findBlock(blockKeyOf(plan[j].key), recent);
  for (size_t j = 0; j < plan.size(); ++j) {
    if (j + kBlockAhead < plan.size()) {
      Offer& ahead = plan[j + kBlockAhead];
      const VoxelKey b = blockKeyOf(ahead.key);
      ahead.block = findBlock(b, recent);
      if (ahead.block != kAbsent)
        __builtin_prefetch(&shard.blocks[ahead.block].slots[placeInBlock(ahead.key, b)]);
    }
    if (j + kRegionAhead < plan.size()) {
      const Offer& ahead = plan[j + kRegionAhead];
      if (ahead.block != kAbsent) {
        const uint32_t slot =
            shard.blocks[ahead.block].slots[placeInBlock(ahead.key, blockKeyOf(ahead.key))];
        if (slot != kAbsent) __builtin_prefetch(&shard.slots[slot]);
      }
    }
    const Eigen::Vector3f& f = plan[j].point;
    const RegionKey& k = plan[j].key;
    const VoxelKey b = blockKeyOf(k);
    const uint32_t block = findBlock(b, recent);
    uint32_t slot = block == kAbsent ? kAbsent : shard.blocks[block].slots[placeInBlock(k, b)];
    // The cell within the region, from the same float point the replica sees.
    const Eigen::Vector3d local =
        f.cast<double>() * inverse_resolution - Eigen::Vector3d(k.x, k.y, k.z) * double(n);
    const int32_t key[3] = {k.x, k.y, k.z};
    std::array<int64_t, 3> g;
    int bit = 0;
    for (int a = 0; a < 3; ++a) {
      const int c = std::clamp(static_cast<int>(std::floor(local(a))), 0, n - 1);
      bit = bit * n + c;
      g[a] = int64_t{key[a]} * n + c;
    }
    const uint64_t cell = uint64_t{1} << bit;
    if (slot != kAbsent) {
      if (shard.slots[slot].cells & cell) continue;
      if (full_after > 0 && shard.slots[slot].crowded_in_row >= full_after) {
        ++shard.full_out;
        continue;
      }
    }
    if (crowded(f, g, shard, slot == kAbsent ? nullptr : &shard.slots[slot], recent)) {
      ++shard.crowded_out;
      // At full_after the region is full: it keeps what it holds, its run as it is (already in
      // the smallest class that holds it; a run is not shrunk in place).
      if (slot != kAbsent && full_after > 0) ++shard.slots[slot].crowded_in_row;
      continue;
    }
    if (cap && points() >= *cap) {
      ++shard.refused;  // at the cap no region is made either: memory stays bounded
      continue;
    }
    if (slot == kAbsent) slot = shard.newRegion(k, b, block, recent);  // only for a kept point
    Region& region = shard.slots[slot];
    region.crowded_in_row = 0;
    region.cells |= cell;
    region.append(shard.runs, f);
    ++shard.points;
    shard.added.push_back(f);
  }
}

}  // namespace stlio
