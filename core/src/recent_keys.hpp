#pragma once
// A small direct-mapped cache of recent voxel lookups in front of a large hash map.
//
// A scan's points come ring after ring or column after column: the voxel a point falls in was
// usually looked up a few dozen points earlier. The maps behind (static map, M_scc, M_t's cells)
// hold megabytes, so each lookup there is a cache miss; a hit here is an L1 access. A
// hand-written cache because no hash-map library offers one; the values are slot indices into
// the caller's stable storage, so inserting into the map behind never makes them stale.
#include <array>
#include <cstddef>
#include <cstdint>

#include "voxel_key.hpp"

namespace stlio {

template <size_t N = 512>
class RecentKeys {
  static_assert((N & (N - 1)) == 0, "RecentKeys: N must be a power of two");

 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  // The slot cached for k, or kNone.
  uint32_t find(const VoxelKey& k) const {
    const Entry& e = entries_[indexOf(k)];
    return e.slot != kNone && e.key == k ? e.slot : kNone;
  }
  void put(const VoxelKey& k, uint32_t slot) { entries_[indexOf(k)] = Entry{k, slot}; }

 private:
  struct Entry {
    VoxelKey key;
    uint32_t slot = kNone;
  };
  // Neighbouring voxels must land in different entries: a product per axis spreads them.
  static size_t indexOf(const VoxelKey& k) {
    const uint32_t h = static_cast<uint32_t>(k.x) * 73856093u ^
                       static_cast<uint32_t>(k.y) * 19349663u ^
                       static_cast<uint32_t>(k.z) * 83492791u;
    return (h ^ (h >> 15)) & (N - 1);
  }
  std::array<Entry, N> entries_{};
};

}  // namespace stlio
