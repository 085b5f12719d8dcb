#include "stlio/core/static_map.hpp"

#include <tsl/robin_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "point_lists.hpp"
#include "recent_keys.hpp"
#include "voxel_key.hpp"

namespace stlio {
namespace {

struct RegionKeyHash {
  size_t operator()(const RegionKey& k) const noexcept {
    return VoxelKeyHash()(VoxelKey{k.x, k.y, k.z});
  }
};

// Buckets per region key: robin_map's default of 0.5 leaves at least half the table empty, and
// the index of a large map is then a third of its memory; robin-hood probing stays short when
// fuller, and the key hash mixes well (voxel_key.hpp).
constexpr float kMaxLoadFactor = 0.8f;

// Keys come from the float point as stored and sent, so map and replica always agree.
std::optional<RegionKey> regionOf(const Eigen::Vector3f& p, double inverse) {
  const std::optional<VoxelKey> k = voxelKeyOf(p.cast<double>(), inverse);
  if (!k) return std::nullopt;
  return RegionKey{k->x, k->y, k->z};
}

// Recent block lookups of one update (block key -> block).
using RegionCache = RecentKeys<>;

// A heap block's bookkeeping (glibc: 8 bytes, rounded up to 16).
constexpr size_t kHeapBlockOverhead = 16;

size_t pointsBytes(const std::vector<Eigen::Vector3f>& points) {
  return points.capacity() == 0 ? 0
                                : points.capacity() * sizeof(Eigen::Vector3f) + kHeapBlockOverhead;
}

bool keyLess(const RegionKey& a, const RegionKey& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// The canonical snapshot shared by map and replica: regions sorted by key, each region's points
// in the order they were added. `regions` pairs each RegionKey with whatever
// `appendRegion(value, out)` needs to append that region's points to `out`.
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

}  // namespace

// The map's regions live in a vector (their index holds their slot), so a slot stays valid
// while regions are added and the lookup cache can remember it. A region's points are a vector of
// their own, not a PointLists list: the spacing search reads them for every point offered, and
// contiguous points are faster to scan than a chain of nodes.
//
// The index is two-level: blocks of 4 x 4 x 4 regions in a hash map, each block an array of its
// regions' slots. A scan touches tens of thousands of regions, most of them for the first time
// in that scan, and in a flat table of regions each first touch was a cache miss; a point's own
// region and the neighbours its spacing search asks for mostly share a block, and the table of
// blocks is a sixteenth the size. On surfaces a block holds about 11 regions, so the blocks cost
// what the flat table's buckets did.
struct StaticMap::Impl {
  struct Region {
    uint64_t cells = 0;  // occupied resolution cells, bit (x * n + y) * n + z
    std::vector<Eigen::Vector3f> points;
  };
  static constexpr int32_t kBlockEdge = 4;  // regions per block edge
  static constexpr int kBlockRegions = kBlockEdge * kBlockEdge * kBlockEdge;
  // A slot for "no region", in blocks and in the lookup cache (which remembers absences too: a
  // block created later in the same update is put into the cache, replacing it).
  static constexpr uint32_t kAbsent = RegionCache::kNone - 1;
  struct Block {
    std::array<uint32_t, kBlockRegions> slots;  // per region of the block, kAbsent for none
    uint32_t regions = 0;
  };
  // Region key -> its block's key and its place in the block. Keys stay within +-2^30
  // (voxelKeyOf), so -v cannot overflow.
  static int32_t blockOf(int32_t v) {
    return v >= 0 ? v / kBlockEdge : -((-v - 1) / kBlockEdge) - 1;
  }
  static VoxelKey blockKeyOf(const RegionKey& k) {
    return VoxelKey{blockOf(k.x), blockOf(k.y), blockOf(k.z)};
  }
  static int placeInBlock(const RegionKey& k, const VoxelKey& b) {
    return ((k.x - b.x * kBlockEdge) * kBlockEdge + (k.y - b.y * kBlockEdge)) * kBlockEdge +
           (k.z - b.z * kBlockEdge);
  }

  Impl() { block_index.max_load_factor(kMaxLoadFactor); }
  tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> block_index;
  std::vector<Block> blocks;
  std::vector<uint32_t> free_blocks;
  std::vector<Region> slots;
  // Per slot: points offered for a free cell but crowded out since the region last kept one; at
  // full_after (at most 255) the region is full. A vector of its own: Region stays 32 bytes.
  std::vector<uint8_t> crowded_in_row;
  std::vector<uint32_t> free_slots;
  size_t regions = 0;
  uint64_t version = 0;
  size_t points = 0;
  size_t refused = 0, crowded_out = 0, full_out = 0;
  uint32_t full_after = 0;
  int cells_per_edge = 4;
  double inverse_resolution = 20.0, inverse_region = 5.0;
  double spacing = 0.05;
  float spacing2 = 0.0025f;
  int window = 1;  // cells on each side a kept point within `spacing` can lie in

  uint32_t findBlock(const VoxelKey& b) const {
    const auto it = block_index.find(b);
    return it == block_index.end() ? kAbsent : it->second;
  }
  uint32_t findBlock(const VoxelKey& b, RegionCache& recent) const {
    uint32_t block = recent.find(b);
    if (block == RegionCache::kNone) {
      block = findBlock(b);
      recent.put(b, block);
    }
    return block;
  }
  // The slot of region k, or kAbsent.
  uint32_t lookup(const RegionKey& k, RegionCache& recent) const {
    const VoxelKey b = blockKeyOf(k);
    const uint32_t block = findBlock(b, recent);
    return block == kAbsent ? kAbsent : blocks[block].slots[placeInBlock(k, b)];
  }

  // Files a new region's slot under k, making its block if need be.
  void fileRegion(const RegionKey& k, uint32_t slot, RegionCache& recent) {
    const VoxelKey b = blockKeyOf(k);
    uint32_t block = findBlock(b, recent);
    if (block == kAbsent) {
      if (free_blocks.empty()) {
        block = static_cast<uint32_t>(blocks.size());
        blocks.emplace_back();
      } else {
        block = free_blocks.back();
        free_blocks.pop_back();
      }
      blocks[block].slots.fill(kAbsent);
      blocks[block].regions = 0;
      block_index.emplace(b, block);
      recent.put(b, block);
    }
    blocks[block].slots[placeInBlock(k, b)] = slot;
    ++blocks[block].regions;
    ++regions;
  }

  // Drops region k (if held) and returns whether it was; its block goes when it empties.
  bool dropRegion(const RegionKey& k) {
    const VoxelKey b = blockKeyOf(k);
    const auto it = block_index.find(b);
    if (it == block_index.end()) return false;
    Block& block = blocks[it->second];
    uint32_t& slot = block.slots[placeInBlock(k, b)];
    if (slot == kAbsent) return false;
    points -= slots[slot].points.size();
    slots[slot] = Region{};
    crowded_in_row[slot] = 0;
    free_slots.push_back(slot);
    slot = kAbsent;
    --regions;
    if (--block.regions == 0) {
      free_blocks.push_back(it->second);
      block_index.erase(it);
    }
    return true;
  }

  // Every region with its slot, in no particular order.
  std::vector<std::pair<RegionKey, uint32_t>> regionSlots() const {
    std::vector<std::pair<RegionKey, uint32_t>> out;
    out.reserve(regions);
    for (const auto& [b, block] : block_index) {
      const Block& blk = blocks[block];
      for (int i = 0; i < kBlockRegions; ++i) {
        if (blk.slots[i] == kAbsent) continue;
        const int32_t dz = i % kBlockEdge, dy = (i / kBlockEdge) % kBlockEdge,
                      dx = i / (kBlockEdge * kBlockEdge);
        out.emplace_back(
            RegionKey{b.x * kBlockEdge + dx, b.y * kBlockEdge + dy, b.z * kBlockEdge + dz},
            blk.slots[i]);
      }
    }
    return out;
  }

  // Whether a kept point lies within `spacing` of p, whose cell has global coordinates g (region
  // key * cells_per_edge + cell in the region) and whose own region is in `own_slot` (kAbsent if
  // none). Only regions that hold an occupied cell within `window` cells of g are searched,
  // point by point; the own region first, as it most often holds the point that crowds p out.
  // 64-bit cell coordinates: a region key near the 2^30 limit of voxelKeyOf times 4 cells
  // would overflow 32 bits.
  bool crowded(const Eigen::Vector3f& p, const std::array<int64_t, 3>& g, uint32_t own_slot,
               RegionCache& recent) const {
    if (!(spacing > 0)) return false;
    const int64_t n = cells_per_edge;
    const auto regionOfCell = [n](int64_t c) { return c >= 0 ? c / n : -((-c - 1) / n) - 1; };
    // Whether region r, at region coordinates (rx, ry, rz), holds a point within spacing of p.
    const auto holdsNear = [&](const Region& r, int64_t rx, int64_t ry, int64_t rz) {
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
      if (!(r.cells & mask)) return false;
      for (const Eigen::Vector3f& q : r.points)
        if ((q - p).squaredNorm() < spacing2) return true;
      return false;
    };
    const int64_t own[3] = {regionOfCell(g[0]), regionOfCell(g[1]), regionOfCell(g[2])};
    if (own_slot != kAbsent && holdsNear(slots[own_slot], own[0], own[1], own[2])) return true;
    std::array<int64_t, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = regionOfCell(g[a] - window);
      hi[a] = regionOfCell(g[a] + window);
    }
    for (int64_t rx = lo[0]; rx <= hi[0]; ++rx)
      for (int64_t ry = lo[1]; ry <= hi[1]; ++ry)
        for (int64_t rz = lo[2]; rz <= hi[2]; ++rz) {
          if (rx == own[0] && ry == own[1] && rz == own[2]) continue;
          const RegionKey key{static_cast<int32_t>(rx), static_cast<int32_t>(ry),
                              static_cast<int32_t>(rz)};
          const uint32_t slot = lookup(key, recent);
          if (slot != kAbsent && holdsNear(slots[slot], rx, ry, rz)) return true;
        }
    return false;
  }
};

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
    if (!m.dropRegion(*k)) continue;
    delta.removed.push_back(*k);
  }
  const int n = m.cells_per_edge;
  RegionCache recent;  // made after the removals: every block it learns stays valid
  for (const Eigen::Vector3d& p : static_points) {
    const Eigen::Vector3f f = p.cast<float>();
    const std::optional<RegionKey> k = regionOf(f, m.inverse_region);
    if (!k) continue;
    uint32_t slot = m.lookup(*k, recent);
    // The cell within the region, from the same float point the replica sees.
    const Eigen::Vector3d local =
        f.cast<double>() * m.inverse_resolution - Eigen::Vector3d(k->x, k->y, k->z) * double(n);
    const int32_t key[3] = {k->x, k->y, k->z};
    std::array<int64_t, 3> g;
    int bit = 0;
    for (int a = 0; a < 3; ++a) {
      const int c = std::clamp(static_cast<int>(std::floor(local(a))), 0, n - 1);
      bit = bit * n + c;
      g[a] = int64_t{key[a]} * n + c;
    }
    const uint64_t cell = uint64_t{1} << bit;
    if (slot != Impl::kAbsent) {
      if (m.slots[slot].cells & cell) continue;
      if (m.full_after > 0 && m.crowded_in_row[slot] >= m.full_after) {
        ++m.full_out;
        continue;
      }
    }
    if (m.crowded(f, g, slot, recent)) {
      ++m.crowded_out;
      if (slot != Impl::kAbsent && m.full_after > 0 && ++m.crowded_in_row[slot] == m.full_after)
        m.slots[slot].points.shrink_to_fit();  // full: it keeps what it holds
      continue;
    }
    if (m.points >= config_.max_points) {
      ++m.refused;  // at the cap no region is made either: memory stays bounded
      continue;
    }
    if (slot == Impl::kAbsent) {  // made only for a point it keeps
      if (m.free_slots.empty()) {
        slot = static_cast<uint32_t>(m.slots.size());
        m.slots.emplace_back();
        m.crowded_in_row.push_back(0);
      } else {
        slot = m.free_slots.back();
        m.free_slots.pop_back();
      }
      m.fileRegion(*k, slot, recent);
    }
    Impl::Region& region = m.slots[slot];
    m.crowded_in_row[slot] = 0;
    region.cells |= cell;
    region.points.push_back(f);
    ++m.points;
    delta.added.push_back(f);
  }
  return delta;
}

MapSnapshot StaticMap::snapshot() const {
  const Impl& m = *impl_;
  return snapshotOf(m.regionSlots(), m.points, m.version, config_.resolution, config_.removal_voxel,
                    [&](uint32_t slot, std::vector<Eigen::Vector3f>& out) {
                      const std::vector<Eigen::Vector3f>& pts = m.slots[slot].points;
                      out.insert(out.end(), pts.begin(), pts.end());
                    });
}
uint64_t StaticMap::version() const { return impl_->version; }
size_t StaticMap::size() const { return impl_->points; }
size_t StaticMap::refusedPoints() const { return impl_->refused; }
size_t StaticMap::crowdedPoints() const { return impl_->crowded_out; }
size_t StaticMap::fullRegionPoints() const { return impl_->full_out; }

size_t StaticMap::memoryBytes() const {
  const Impl& m = *impl_;
  // A robin_map bucket: the value and its distance from the ideal bucket, padded.
  size_t bytes = m.block_index.bucket_count() * (sizeof(std::pair<VoxelKey, uint32_t>) + 4);
  bytes += m.blocks.capacity() * sizeof(Impl::Block) + m.free_blocks.capacity() * sizeof(uint32_t);
  bytes += m.slots.capacity() * sizeof(Impl::Region) + m.free_slots.capacity() * sizeof(uint32_t) +
           m.crowded_in_row.capacity();
  for (const Impl::Region& r : m.slots) bytes += pointsBytes(r.points);
  return bytes;
}

// The replica holds each region's points as a list in one pool (PointLists): it needs no cell
// mask and no spacing search, only to append, to drop a region and to list it in order.
struct StaticMapReplica::Impl {
  Impl() { regions.max_load_factor(kMaxLoadFactor); }
  tsl::robin_map<RegionKey, PointLists::List, RegionKeyHash> regions;
  PointLists pool;
  uint64_t version = 0;
  double resolution = 0, removal_voxel = 0;
  size_t points = 0;
};

StaticMapReplica::StaticMapReplica() : impl_(std::make_unique<Impl>()) {}
StaticMapReplica::~StaticMapReplica() = default;

void StaticMapReplica::reset(const MapSnapshot& snapshot) {
  if (!(snapshot.removal_voxel > 0))
    throw std::runtime_error("StaticMapReplica: snapshot without a removal voxel size");
  const double inverse = 1.0 / snapshot.removal_voxel;
  for (const Eigen::Vector3f& p : snapshot.points)
    if (!regionOf(p, inverse))
      throw std::runtime_error("StaticMapReplica: non-finite point in the snapshot");
  // Validated: now replace (the old map's memory goes before the new one is built).
  Impl& m = *impl_;
  m.regions = {};
  m.regions.max_load_factor(kMaxLoadFactor);
  m.pool.reset();
  m.version = snapshot.version;
  m.resolution = snapshot.resolution;
  m.removal_voxel = snapshot.removal_voxel;
  m.points = snapshot.points.size();
  for (const Eigen::Vector3f& p : snapshot.points)
    m.pool.append(m.regions[*regionOf(p, inverse)], p);
}

void StaticMapReplica::apply(const MapDelta& delta) {
  Impl& m = *impl_;
  if (delta.version != m.version + 1)
    throw std::runtime_error("StaticMapReplica: delta version " + std::to_string(delta.version) +
                             " does not follow " + std::to_string(m.version) +
                             " (a delta was lost: start again from a snapshot)");
  if (!(delta.removal_voxel > 0) || (m.removal_voxel > 0 && delta.removal_voxel != m.removal_voxel))
    throw std::runtime_error("StaticMapReplica: delta removal voxel " +
                             std::to_string(delta.removal_voxel) + " differs from the map's " +
                             std::to_string(m.removal_voxel));
  const double inverse = 1.0 / delta.removal_voxel;
  std::vector<std::pair<RegionKey, Eigen::Vector3f>> adds;
  adds.reserve(delta.added.size());
  for (const Eigen::Vector3f& p : delta.added) {
    const std::optional<RegionKey> k = regionOf(p, inverse);
    if (!k) throw std::runtime_error("StaticMapReplica: non-finite point in a delta");
    adds.emplace_back(*k, p);
  }
  // Validated: now change.
  m.removal_voxel = delta.removal_voxel;
  m.resolution = delta.resolution;
  for (const RegionKey& k : delta.removed) {
    const auto it = m.regions.find(k);
    if (it == m.regions.end()) continue;
    m.points -= m.pool.clear(it.value());
    m.regions.erase(it);
  }
  for (const auto& [k, p] : adds) m.pool.append(m.regions[k], p);
  m.points += adds.size();
  m.version = delta.version;
}

MapSnapshot StaticMapReplica::snapshot() const {
  const Impl& m = *impl_;
  return snapshotOf(
      std::vector<std::pair<RegionKey, PointLists::List>>(m.regions.begin(), m.regions.end()),
      m.points, m.version, m.resolution, m.removal_voxel,
      [&](const PointLists::List& list, std::vector<Eigen::Vector3f>& out) {
        m.pool.forEach(list, [&](const Eigen::Vector3f& p) { out.push_back(p); });
      });
}
uint64_t StaticMapReplica::version() const { return impl_->version; }
size_t StaticMapReplica::size() const { return impl_->points; }

size_t StaticMapReplica::memoryBytes() const {
  const Impl& m = *impl_;
  return m.regions.bucket_count() * (sizeof(std::pair<RegionKey, PointLists::List>) + 4) +
         m.pool.memoryBytes();
}

}  // namespace stlio
