#pragma once
// VoxelMap's state, shared by the insertion (voxel_map.cpp) and the match (voxel_map_match.cpp).
#include <tsl/robin_map.h>

#include <cstdint>
#include <vector>

#include "stlio/core/voxel_map.hpp"
#include "voxel_key.hpp"
#include "voxel_map_tree.hpp"

namespace stlio {
namespace voxel_map_detail {

// The hash map's value. It carries the root's plane list too, so a match reads the hash bucket
// and then the planes, without a detour through the tree (one cache miss fewer per voxel);
// refreshed whenever the tree rebuilds the list. And it carries the root's place in the running
// insert, found with the same lookup.
struct RootEntry {
  const MatchPlane* planes = nullptr;
  int32_t slot = -1;
  int32_t plane_count = 0;
  uint32_t epoch = 0;  // the insert() that last touched the root
  int32_t batch = -1;  // its index in that insert's `batch`
};

}  // namespace voxel_map_detail

struct VoxelMap::Impl {
  // Per root slot, apart from the trees so that recency updates and batch grouping touch a few
  // compact bytes rather than a tree's cache lines.
  struct SlotLinks {
    int32_t newer = -1, older = -1;  // recency list (slot indices, -1 at the ends)
  };

  explicit Impl(const VoxelMapConfig& c);

  const voxel_map_detail::RootEntry* find(const VoxelKey& key) const {
    const auto it = index.find(key);
    return it == index.end() ? nullptr : &it->second;
  }
  // Valid until the next insertion into `index`.
  voxel_map_detail::RootEntry& findOrCreate(const VoxelKey& key);
  void unlink(int32_t slot);
  void touch(int32_t slot);
  void evictOldest();
  void evict(int32_t slot);  // drops a listed root voxel, its octree freed
  void forgetSome();         // VoxelTree::forgetUnconfirmed on the next few slots
  // The slot's queued refits (VoxelTree::finishBatch), then its plane list's share of `planes`
  // and its index entry's view of the list, when the list was rebuilt.
  void finishTree(int32_t slot);

  VoxelMapConfig config;
  voxel_map_detail::TreeParams params;
  double inverse_size;
  tsl::robin_map<VoxelKey, voxel_map_detail::RootEntry, VoxelKeyHash> index;
  // Slots: trees[s], keys[s] and links[s] describe one root voxel; freed slots are listed in
  // free_slots and reused last-freed first.
  std::vector<voxel_map_detail::VoxelTree> trees;
  std::vector<VoxelKey> keys;
  std::vector<SlotLinks> links;
  std::vector<int32_t> free_slots;
  int32_t newest = -1, oldest = -1;
  size_t planes = 0;
  uint32_t epoch = 0;       // counts insert() calls
  size_t sweep_cursor = 0;  // the next slot forgetSome() looks at
  // Scratch of insert(), kept to reuse its capacity.
  std::vector<int32_t> batch;        // slots touched by the batch, in first-touch order
  std::vector<int32_t> point_batch;  // per input point: its index in `batch`, -1 if skipped
  std::vector<int32_t> offsets, order;
  std::vector<uint8_t> seen;
};

}  // namespace stlio
