#pragma once
// The static map's storage (static_map.cpp: the updates and copies; static_map_fill.cpp: how a
// scan's points are placed), shared by the two.
#include <tsl/robin_map.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "chunked_vector.hpp"
#include "point_runs.hpp"
#include "recent_keys.hpp"
#include "static_map_regions.hpp"
#include "stlio/core/static_map.hpp"
#include "voxel_key.hpp"

namespace stlio {

// The map's regions live in a ChunkedVector (their index holds their slot), so a slot stays
// valid while regions are added and the lookup cache can remember it. A region is one cache
// line: its cell mask, its first four points and where the rest are (a run in its shard's
// PointRuns). Half the regions hold four points or fewer, so the cell test and the spacing search
// over a region cost one cache miss, not two (mask, then a separate point array), and a point
// about 23 bytes in use, not 31 (a std::vector per region; 20 s of the street walk, VLP-16).
//
// The index is two-level: blocks of 4 x 4 x 4 regions in a hash map, each block an array of its
// regions' slots. A scan touches tens of thousands of regions, most of them for the first time
// in that scan, and in a flat table of regions each first touch was a cache miss; a point's own
// region and the neighbours its spacing search asks for mostly share a block. On surfaces a
// block holds about 11 regions, so the blocks cost what the flat table's buckets did.
//
// Two cores share an update: the blocks fall into stripes along x, one block (0.8 m) wide, and
// stripe s into shard s mod 4, each shard with its own index and storage. A point's spacing
// search reaches at most into the next region, so into the next stripe: shards 0 and 2 never
// touch each other's stripes and are filled at the same time while 1 and 3 stand still, then 1
// and 3. A scan's points are thus offered shard by shard (0, 2, 1, 3), each shard's in input
// order; the result does not depend on the number of threads.
struct StaticMap::Impl {
  // Recent block lookups of one pass over a stripe class (block key -> block).
  using RegionCache = RecentKeys<>;
  // floor(v / n) for n > 0 (integer division truncates towards zero). |v| stays far below the
  // type's limit (keys within 2^30, cells 4 times that), so -v cannot overflow.
  template <class Int>
  static Int floorDiv(Int v, Int n) {
    return v >= 0 ? v / n : -((-v - 1) / n) - 1;
  }

  struct alignas(64) Region {
    static constexpr uint32_t kInline = 4;
    uint64_t cells = 0;     // occupied resolution cells, bit (x * n + y) * n + z
    uint32_t overflow = 0;  // points kInline.. : their run in the shard's PointRuns
    uint8_t count = 0;      // points held, at most 64 (one per cell)
    uint8_t overflow_class = 0;
    // Points offered for a free cell but crowded out since the region last kept one; at
    // full_after (at most 255) the region is full.
    uint8_t crowded_in_row = 0;
    // The first points, in the order added (zeros past count: copies read no indeterminate value).
    std::array<Eigen::Vector3f, kInline> first = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(),
                                                  Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};

    // Calls f on every point, in the order added, until it returns true; returns whether it did.
    template <class F>
    bool anyPoint(const PointRuns& runs, const F& f) const {
      const uint32_t here = std::min<uint32_t>(count, kInline);
      for (uint32_t i = 0; i < here; ++i)
        if (f(first[i])) return true;
      if (count <= kInline) return false;
      const Eigen::Vector3f* rest = runs.data(overflow);
      for (uint32_t i = 0; i < count - kInline; ++i)
        if (f(rest[i])) return true;
      return false;
    }
    void append(PointRuns& runs, const Eigen::Vector3f& p) {
      if (count < kInline)
        first[count] = p;
      else
        runs.append(overflow, overflow_class, count - kInline, p);
      ++count;
    }
    void appendTo(const PointRuns& runs, std::vector<Eigen::Vector3f>& out) const {
      out.insert(out.end(), first.begin(), first.begin() + std::min<uint32_t>(count, kInline));
      if (count > kInline) {
        const Eigen::Vector3f* rest = runs.data(overflow);
        out.insert(out.end(), rest, rest + (count - kInline));
      }
    }
  };
  static_assert(sizeof(Region) == 64, "a region is one cache line");
  static constexpr int32_t kBlockEdge = 4;  // regions per block edge
  static constexpr int kBlockRegions = kBlockEdge * kBlockEdge * kBlockEdge;
  static constexpr int kShards = 4;
  // Shards 0 and 2 are filled at once, then 1 and 3; their points are listed in this order.
  static constexpr std::array<int, kShards> kFillOrder = {0, 2, 1, 3};
  // A slot for "no region", in blocks and in the lookup cache (which remembers absences too: a
  // block created later in the same pass is put into the cache, replacing it).
  static constexpr uint32_t kAbsent = RegionCache::kNone - 1;
  // 256 bytes, a power of two as jemalloc's size classes are: the count of regions it holds is
  // kept apart (Shard::block_regions), or every chunk of blocks would waste a fifth.
  struct Block {
    std::array<uint32_t, kBlockRegions> slots;  // per region of the block, kAbsent for none
  };

  // Region key -> its block's key and its place in the block.
  static int32_t blockOf(int32_t v) { return floorDiv(v, kBlockEdge); }
  static VoxelKey blockKeyOf(const RegionKey& k) {
    return VoxelKey{blockOf(k.x), blockOf(k.y), blockOf(k.z)};
  }
  static int placeInBlock(const RegionKey& k, const VoxelKey& b) {
    return ((k.x - b.x * kBlockEdge) * kBlockEdge + (k.y - b.y * kBlockEdge)) * kBlockEdge +
           (k.z - b.z * kBlockEdge);
  }
  static int shardOf(const VoxelKey& block) { return ((block.x % kShards) + kShards) % kShards; }

  // A point offered to a shard, and its block as looked up ahead of placing it (kAbsent when
  // none was, or the block was not there yet).
  struct Offer {
    Eigen::Vector3f point;
    RegionKey key;
    uint32_t block = kAbsent;
  };

  // One stripe class: its regions and counters, written by one task at a time.
  struct Shard {
    Shard() { block_index.max_load_factor(static_map_detail::kMaxLoadFactor); }
    tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> block_index;
    ChunkedVector<Block, 4, 10> blocks;  // 16 blocks (4 KB) growing to 1024 (256 KB) a chunk
    std::vector<uint8_t> block_regions;  // per block: the regions it holds, 1 to 64
    std::vector<uint32_t> free_blocks;
    ChunkedVector<Region, 6, 12> slots;  // 64 regions (4 KB) growing to 4096 (256 KB) a chunk
    PointRuns runs;                      // the regions' points past their first kInline
    std::vector<uint32_t> free_slots;
    size_t regions = 0, points = 0;
    size_t refused = 0, crowded_out = 0, full_out = 0;
    std::vector<uint32_t> offered;       // this update: indices of the points in this shard
    std::vector<Offer> plan;             // this update: those points with their region keys
    std::vector<Eigen::Vector3f> added;  // this update: the points kept, in order

    uint32_t findBlock(const VoxelKey& b) const {
      const auto it = block_index.find(b);
      return it == block_index.end() ? kAbsent : it->second;
    }
    // A slot for a new region of key k in block b (made if need be, and then cached).
    uint32_t newRegion(const RegionKey& k, const VoxelKey& b, uint32_t block, RegionCache& recent) {
      uint32_t slot;
      if (free_slots.empty()) {
        slot = static_cast<uint32_t>(slots.size());
        slots.emplace_back();
      } else {
        slot = free_slots.back();
        free_slots.pop_back();
      }
      if (block == kAbsent) {
        if (free_blocks.empty()) {
          block = static_cast<uint32_t>(blocks.size());
          blocks.emplace_back();
          block_regions.push_back(0);
        } else {
          block = free_blocks.back();
          free_blocks.pop_back();
        }
        blocks[block].slots.fill(kAbsent);
        block_regions[block] = 0;
        block_index.emplace(b, block);
        recent.put(b, block);
      }
      blocks[block].slots[placeInBlock(k, b)] = slot;
      ++block_regions[block];
      ++regions;
      return slot;
    }
    // Drops region k (if held) and returns whether it was; its block goes when it empties.
    bool dropRegion(const RegionKey& k, const VoxelKey& b) {
      const auto it = block_index.find(b);
      if (it == block_index.end()) return false;
      Block& block = blocks[it->second];
      uint32_t& slot = block.slots[placeInBlock(k, b)];
      if (slot == kAbsent) return false;
      Region& region = slots[slot];
      points -= region.count;
      if (region.count > Region::kInline) runs.release(region.overflow, region.overflow_class);
      region = Region{};
      free_slots.push_back(slot);
      slot = kAbsent;
      --regions;
      if (--block_regions[it->second] == 0) {
        free_blocks.push_back(it->second);
        block_index.erase(it);
      }
      return true;
    }
    size_t memoryBytes() const {
      // A robin_map bucket: the value and its distance from the ideal bucket, padded.
      size_t bytes = block_index.bucket_count() * (sizeof(std::pair<VoxelKey, uint32_t>) + 4);
      bytes += blocks.memoryBytes() + block_regions.capacity() +
               free_blocks.capacity() * sizeof(uint32_t);
      bytes += slots.memoryBytes() + free_slots.capacity() * sizeof(uint32_t);
      bytes += offered.capacity() * sizeof(uint32_t) + plan.capacity() * sizeof(Offer) +
               added.capacity() * sizeof(Eigen::Vector3f);
      return bytes + runs.memoryBytes();
    }
  };

  std::array<Shard, kShards> shards;
  uint64_t version = 0;
  uint32_t full_after = 0;
  int cells_per_edge = 4;
  double inverse_resolution = 20.0, inverse_region = 5.0;
  double spacing = 0.05;
  float spacing2 = 0.0025f;
  int window = 1;  // cells on each side a kept point within `spacing` can lie in
  const std::vector<Eigen::Vector3d>* offered = nullptr;  // the points of the update under way

  // A count summed over the shards.
  size_t total(size_t Shard::*count) const {
    size_t n = 0;
    for (const Shard& s : shards) n += s.*count;
    return n;
  }
  size_t points() const { return total(&Shard::points); }

  // The block of key b, through the pass's cache; any shard (the caller's, or one that stands
  // still during the pass).
  uint32_t findBlock(const VoxelKey& b, RegionCache& recent) const {
    uint32_t block = recent.find(b);
    if (block == RegionCache::kNone) {
      block = shards[shardOf(b)].findBlock(b);
      recent.put(b, block);
    }
    return block;
  }
  // Region k and the shard that holds it, or a null region.
  std::pair<const Shard*, const Region*> regionAt(const RegionKey& k, RegionCache& recent) const {
    const VoxelKey b = blockKeyOf(k);
    const uint32_t block = findBlock(b, recent);
    const Shard& s = shards[shardOf(b)];
    if (block == kAbsent) return {&s, nullptr};
    const uint32_t slot = s.blocks[block].slots[placeInBlock(k, b)];
    return {&s, slot == kAbsent ? nullptr : &s.slots[slot]};
  }

  // Whether a kept point lies within `spacing` of p, whose cell has global coordinates g (region
  // key * cells_per_edge + cell in the region) and whose own region is `own` (null if none).
  // Only regions that hold an occupied cell within `window` cells of g are searched, point by
  // point; the own region first, as it most often holds the point that crowds p out.
  // 64-bit cell coordinates: a region key near the 2^30 limit of voxelKeyOf times 4 cells
  // would overflow 32 bits.
  bool crowded(const Eigen::Vector3f& p, const std::array<int64_t, 3>& g, const Shard& shard,
               const Region* own, RegionCache& recent) const;

  // Offers shard s its points of this update, in input order. With a cap, the map's total is
  // checked point by point (only while no other shard is being filled).
  //
  // Consecutive points rarely share a region (a VLP-16 cloud lists its rings column by column),
  // so each point's block slot and region are cache misses, one waiting for the other. They are
  // prefetched: the block kBlockAhead points ahead, the region kRegionAhead ahead. Only hints:
  // each point is placed with fresh lookups, so blocks and regions made meanwhile count.
  void fill(int s, std::optional<size_t> cap);
};

}  // namespace stlio
