// The long-term map's root voxels: a hash map from integer voxel index to an octree, the batch
// insertion, and the recency order that bounds the map's size.
#include "stlio/core/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "voxel_map_impl.hpp"

namespace stlio {
namespace {

using voxel_map_detail::TreeParams;
using voxel_map_detail::VoxelTree;

TreeParams treeParams(const VoxelMapConfig& c) {
  if (!(c.voxel_size > 0) || !std::isfinite(c.voxel_size)) {
    throw std::invalid_argument("VoxelMap: voxel_size must be positive, got " +
                                std::to_string(c.voxel_size));
  }
  // Deeper than 20 layers the cells are below a micrometre per metre of voxel: a typo.
  if (c.max_layer < 0 || c.max_layer > 20) {
    throw std::invalid_argument("VoxelMap: max_layer must be in [0, 20], got " +
                                std::to_string(c.max_layer));
  }
  TreeParams p;
  p.voxel_size = c.voxel_size;
  p.max_layer = c.max_layer;
  p.min_points = std::max(c.min_points_to_fit, 3);
  p.planarity_threshold = c.planarity_threshold;
  p.max_points = std::max(c.max_points_per_plane, 1);
  if (c.confirm_scans < 1) {
    throw std::invalid_argument("VoxelMap: confirm_scans must be at least 1, got " +
                                std::to_string(c.confirm_scans));
  }
  p.confirm_scans = c.confirm_scans;
  p.forget_after = c.forget_after;
  return p;
}

}  // namespace

VoxelMap::Impl::Impl(const VoxelMapConfig& c)
    : config(c), params(treeParams(c)), inverse_size(1 / c.voxel_size) {}

voxel_map_detail::RootEntry& VoxelMap::Impl::findOrCreate(const VoxelKey& key) {
  const auto [it, inserted] = index.try_emplace(key);
  if (!inserted) return it.value();
  int32_t slot;
  if (!free_slots.empty()) {
    slot = free_slots.back();
    free_slots.pop_back();
  } else {
    slot = static_cast<int32_t>(trees.size());
    trees.emplace_back();
    keys.emplace_back();
    links.emplace_back();
  }
  it.value().slot = slot;
  keys[slot] = key;
  const Eigen::Vector3d corner(key.x, key.y, key.z);
  trees[slot] = VoxelTree(corner * config.voxel_size, config.voxel_size);
  return it.value();
}

void VoxelMap::Impl::unlink(int32_t slot) {
  SlotLinks& l = links[slot];
  (l.newer >= 0 ? links[l.newer].older : newest) = l.older;
  (l.older >= 0 ? links[l.older].newer : oldest) = l.newer;
  l.newer = l.older = -1;
}

// Moves a root to the newest end. The list order is the order of last updates, a function of the
// input sequence only, so evictions are deterministic.
void VoxelMap::Impl::touch(int32_t slot) {
  if (slot == newest) return;
  // A listed root other than the newest has a newer neighbour; a new root is not listed yet.
  if (links[slot].newer >= 0) unlink(slot);
  links[slot].older = newest;
  if (newest >= 0) links[newest].newer = slot;
  newest = slot;
  if (oldest < 0) oldest = slot;
}

void VoxelMap::Impl::evictOldest() { evict(oldest); }

void VoxelMap::Impl::evict(int32_t slot) {
  unlink(slot);
  index.erase(keys[slot]);
  planes -= trees[slot].planes().size();
  trees[slot] = VoxelTree();  // frees the octree
  free_slots.push_back(slot);
}

VoxelMap::VoxelMap(const VoxelMapConfig& config) : impl_(std::make_unique<Impl>(config)) {}
VoxelMap::~VoxelMap() = default;
VoxelMap::VoxelMap(VoxelMap&&) noexcept = default;
VoxelMap& VoxelMap::operator=(VoxelMap&&) noexcept = default;

void VoxelMap::insert(const std::vector<PointWithCov>& points) {
  Impl& m = *impl_;
  if (++m.epoch == 0) {  // wrapped after 2^32 calls: no entry may claim the new epoch
    for (auto it = m.index.begin(); it != m.index.end(); ++it) it.value().epoch = 0;
    m.epoch = 1;
  }
  // 1. Each point's root, created if new. Consecutive points often share a voxel: the hash
  //    lookup is skipped then.
  m.point_batch.assign(points.size(), -1);
  VoxelKey last_key;
  int32_t last_batch = -1;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].cov.allFinite()) continue;
    const std::optional<VoxelKey> key = voxelKeyOf(points[i].point, m.inverse_size);
    if (!key) continue;  // non-finite or absurdly far
    if (last_batch < 0 || !(*key == last_key)) {
      voxel_map_detail::RootEntry& entry = m.findOrCreate(*key);
      if (entry.epoch != m.epoch) {
        entry.epoch = m.epoch;
        entry.batch = static_cast<int32_t>(m.batch.size());
        m.batch.push_back(entry.slot);
      }
      last_key = *key;
      last_batch = entry.batch;
    }
    m.point_batch[i] = last_batch;
  }

  // 2. The points grouped by root, each group in input order (a stable counting sort): a root's
  //    octree stays in cache while its points go in, and every node still sees its points in
  //    input order, so the result is that of inserting them one by one (roots are independent).
  const size_t roots = m.batch.size();
  m.offsets.assign(roots + 1, 0);
  for (const int32_t b : m.point_batch) {
    if (b >= 0) ++m.offsets[b + 1];
  }
  for (size_t b = 0; b < roots; ++b) m.offsets[b + 1] += m.offsets[b];
  m.order.resize(m.offsets[roots]);
  for (size_t i = 0; i < points.size(); ++i) {
    const int32_t b = m.point_batch[i];
    if (b >= 0) m.order[m.offsets[b]++] = static_cast<int32_t>(i);
  }
  // 3. Each root's points into its octree, then its refits. offsets[b] now ends group b; group b
  //    starts where group b - 1 ends.
  for (size_t b = 0; b < roots; ++b) {
    // Two steps ahead for the tree object (it holds the node pointer), one for its nodes.
    if (b + 2 < roots) __builtin_prefetch(&m.trees[m.batch[b + 2]]);
    if (b + 1 < roots) m.trees[m.batch[b + 1]].prefetch();
    const int32_t slot = m.batch[b];
    VoxelTree& tree = m.trees[slot];
    for (int32_t k = b == 0 ? 0 : m.offsets[b - 1]; k < m.offsets[b]; ++k) {
      const PointWithCov& p = points[m.order[k]];
      tree.add(p.point, p.cov, m.params, m.epoch);
    }
    m.finishTree(slot);
  }

  // 4. Recency: every point counts as an update of its root, even one a frozen node ignores (a
  //    well-observed area around the sensor must not be the first to be forgotten). Touching the
  //    roots in the order of their last point gives the order per-point touches would.
  m.seen.assign(roots, 0);
  m.order.clear();  // reused: batch indices by last point, latest first
  for (size_t i = points.size(); i-- > 0;) {
    const int32_t b = m.point_batch[i];
    if (b >= 0 && !m.seen[b]) {
      m.seen[b] = 1;
      m.order.push_back(b);
    }
  }
  for (size_t k = m.order.size(); k-- > 0;) m.touch(m.batch[m.order[k]]);
  m.batch.clear();

  m.forgetSome();
  while (m.index.size() > m.config.max_voxels) m.evictOldest();
}

void VoxelMap::Impl::finishTree(int32_t slot) {
  VoxelTree& tree = trees[slot];
  planes -= tree.planes().size();
  const bool rebuilt = tree.finishBatch(params);
  planes += tree.planes().size();
  if (!rebuilt) return;
  voxel_map_detail::RootEntry& entry = index.find(keys[slot]).value();
  entry.planes = tree.planes().data();
  entry.plane_count = static_cast<int32_t>(tree.planes().size());
}

// A few slots per insert, round robin: every voxel is looked at about once per forget_after
// inserts, at a cost spread evenly over the scans.
void VoxelMap::Impl::forgetSome() {
  if (params.forget_after == 0 || trees.empty()) return;
  const size_t visits = std::min(trees.size(), trees.size() / params.forget_after + 16);
  for (size_t k = 0; k < visits; ++k) {
    const auto slot = static_cast<int32_t>(sweep_cursor);
    sweep_cursor = (sweep_cursor + 1) % trees.size();
    VoxelTree& tree = trees[slot];
    if (tree.empty()) continue;  // a freed slot
    switch (tree.forgetUnconfirmed(epoch, params)) {
      case voxel_map_detail::ForgetResult::kUnchanged:
        break;
      case voxel_map_detail::ForgetResult::kEmpty:
        evict(slot);
        break;
      case voxel_map_detail::ForgetResult::kChanged:
        finishTree(slot);  // no refit is queued: refreshes the plane list
        break;
    }
  }
}

size_t VoxelMap::voxelCount() const { return impl_->index.size(); }
size_t VoxelMap::planeCount() const { return impl_->planes; }

size_t VoxelMap::nodeCount() const {
  size_t nodes = 0;
  for (const auto& [key, entry] : impl_->index) nodes += impl_->trees[entry.slot].nodeCount();
  return nodes;
}

size_t VoxelMap::memoryBytes() const {
  const Impl& m = *impl_;
  // A robin_map bucket: the value and its distance from the ideal bucket, padded.
  size_t bytes =
      m.index.bucket_count() * (sizeof(std::pair<VoxelKey, voxel_map_detail::RootEntry>) + 8);
  bytes += m.trees.capacity() * sizeof(voxel_map_detail::VoxelTree) +
           m.keys.capacity() * sizeof(VoxelKey) + m.links.capacity() * sizeof(Impl::SlotLinks) +
           m.free_slots.capacity() * sizeof(int32_t);
  for (const voxel_map_detail::VoxelTree& t : m.trees) bytes += t.memoryBytes();
  bytes +=
      (m.batch.capacity() + m.point_batch.capacity() + m.offsets.capacity() + m.order.capacity()) *
          sizeof(int32_t) +
      m.seen.capacity();
  return bytes;
}
const VoxelMapConfig& VoxelMap::config() const { return impl_->config; }

}  // namespace stlio
