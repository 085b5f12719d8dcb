#pragma once
// What the static map and its replica share: region keys from points, their hash, and the
// canonical snapshot order, so that map and replica always agree.
#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "stlio/core/static_map.hpp"
#include "voxel_key.hpp"

namespace stlio::static_map_detail {

struct RegionKeyHash {
  size_t operator()(const RegionKey& k) const noexcept {
    return VoxelKeyHash()(VoxelKey{k.x, k.y, k.z});
  }
};

// Buckets per key: robin_map's default of 0.5 leaves at least half the table empty, and the
// index of a large map is then a third of its memory; robin-hood probing stays short when
// fuller, and the key hash mixes well (voxel_key.hpp).
constexpr float kMaxLoadFactor = 0.8f;

// Keys come from the float point as stored and sent, so map and replica always agree.
inline std::optional<RegionKey> regionOf(const Eigen::Vector3f& p, double inverse) {
  const std::optional<VoxelKey> k = voxelKeyOf(p.cast<double>(), inverse);
  if (!k) return std::nullopt;
  return RegionKey{k->x, k->y, k->z};
}

inline bool keyLess(const RegionKey& a, const RegionKey& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// The canonical snapshot: regions sorted by key, each region's points in the order they were
// added. `regions` pairs each RegionKey with whatever `appendRegion(value, out)` needs to append
// that region's points to `out`.
template <class Value, class AppendRegion>
MapSnapshot snapshotOf(std::vector<std::pair<RegionKey, Value>> regions, size_t points,
                       uint64_t version, double resolution, double removal_voxel,
                       const AppendRegion& appendRegion) {
  std::sort(regions.begin(), regions.end(),
            [](const auto& a, const auto& b) { return keyLess(a.first, b.first); });
  MapSnapshot s;
  s.version = version;
  s.resolution = resolution;
  s.removal_voxel = removal_voxel;
  s.points.reserve(points);
  for (const auto& [key, value] : regions) appendRegion(value, s.points);
  return s;
}

}  // namespace stlio::static_map_detail
