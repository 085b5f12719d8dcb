#pragma once
// VoxelMap's state, shared by the insertion (voxel_map.cpp) and the match (voxel_map_match.cpp).
#include <tsl/robin_map.h>

#include <cstdint>
#include <vector>

#include "stlio/core/voxel_map.hpp"
#include "voxel_map_key.hpp"
#include "voxel_map_tree.hpp"

namespace stlio {

struct VoxelMap::Impl {
  // Per root slot, apart from the trees so that recency updates and batch grouping touch a few
  // compact bytes rather than a tree's cache lines.
  struct SlotLinks {
    int32_t newer = -1, older = -1;  // recency list (slot indices, -1 at the ends)
    int32_t batch = -1;              // index in `batch` while an insert runs, else -1
  };

  explicit Impl(const VoxelMapConfig& c);

  const voxel_map_detail::VoxelTree* find(const voxel_map_detail::RootKey& key) const {
    const auto it = index.find(key);
    return it == index.end() ? nullptr : &trees[it->second];
  }
  int32_t findOrCreate(const voxel_map_detail::RootKey& key);
  void unlink(int32_t slot);
  void touch(int32_t slot);
  void evictOldest();

  VoxelMapConfig config;
  voxel_map_detail::TreeParams params;
  double inverse_size;
  tsl::robin_map<voxel_map_detail::RootKey, int32_t, voxel_map_detail::RootKeyHash> index;
  // Slots: trees[s], keys[s] and links[s] describe one root voxel; freed slots are listed in
  // free_slots and reused last-freed first.
  std::vector<voxel_map_detail::VoxelTree> trees;
  std::vector<voxel_map_detail::RootKey> keys;
  std::vector<SlotLinks> links;
  std::vector<int32_t> free_slots;
  int32_t newest = -1, oldest = -1;
  size_t planes = 0;
  // Scratch of insert(), kept to reuse its capacity.
  std::vector<int32_t> batch;        // slots touched by the batch, in first-touch order
  std::vector<int32_t> point_batch;  // per input point: its index in `batch`, -1 if skipped
  std::vector<int32_t> offsets, order;
  std::vector<uint8_t> seen;
};

}  // namespace stlio
