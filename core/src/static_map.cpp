#include "stlio/core/static_map.hpp"

#include <tbb/parallel_invoke.h>
#include <tsl/robin_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "chunked_vector.hpp"
#include "point_runs.hpp"
#include "recent_keys.hpp"
#include "static_map_regions.hpp"
#include "voxel_key.hpp"

namespace stlio {

using static_map_detail::kMaxLoadFactor;
using static_map_detail::regionOf;
using static_map_detail::snapshotOf;

namespace {

// Recent block lookups of one pass over a stripe class (block key -> block).
using RegionCache = RecentKeys<>;

// floor(v / n) for n > 0 (integer division truncates towards zero). |v| stays far below the
// type's limit (keys within 2^30, cells 4 times that), so -v cannot overflow.
template <class Int>
Int floorDiv(Int v, Int n) {
  return v >= 0 ? v / n : -((-v - 1) / n) - 1;
}

}  // namespace

// The map's regions live in a vector (their index holds their slot), so a slot stays valid
// while regions are added and the lookup cache can remember it. A region is one cache line: its
// cell mask, its first four points and where the rest are (a run in its shard's PointRuns). Most
// regions hold four points or fewer, so the cell test and the spacing search over a region cost
// one cache miss, not two (mask, then a separate point array), and a point about 20 bytes, not
// 28 (a std::vector per region).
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
  struct Block {
    std::array<uint32_t, kBlockRegions> slots;  // per region of the block, kAbsent for none
    uint32_t regions = 0;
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
    Shard() { block_index.max_load_factor(kMaxLoadFactor); }
    tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> block_index;
    ChunkedVector<Block, 4, 10> blocks;  // 16 blocks (4 KB) growing to 1024 (260 KB) a chunk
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
      if (--block.regions == 0) {
        free_blocks.push_back(it->second);
        block_index.erase(it);
      }
      return true;
    }
    size_t memoryBytes() const {
      // A robin_map bucket: the value and its distance from the ideal bucket, padded.
      size_t bytes = block_index.bucket_count() * (sizeof(std::pair<VoxelKey, uint32_t>) + 4);
      bytes += blocks.memoryBytes() + free_blocks.capacity() * sizeof(uint32_t);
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
               const Region* own, RegionCache& recent) const {
    if (!(spacing > 0)) return false;
    const int64_t n = cells_per_edge;
    const auto regionOfCell = [n](int64_t c) { return floorDiv(c, n); };
    // Whether region r, at region coordinates (rx, ry, rz), holds a point within spacing of p.
    const auto near = [&](const Eigen::Vector3f& q) { return (q - p).squaredNorm() < spacing2; };
    const auto holdsNear = [&](const Shard& s, const Region& r, int64_t rx, int64_t ry,
                               int64_t rz) {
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

  // Offers shard s its points of this update, in input order. With a cap, the map's total is
  // checked point by point (only while no other shard is being filled).
  //
  // Consecutive points rarely share a region (a VLP-16 cloud lists its rings column by column),
  // so each point's block slot and region are cache misses, one waiting for the other. They are
  // prefetched: the block kBlockAhead points ahead, the region kRegionAhead ahead. Only hints:
  // each point is placed with fresh lookups, so blocks and regions made meanwhile count.
  void fill(int s, std::optional<size_t> cap) {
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
        if (slot == kAbsent || full_after == 0) continue;
        Region& r = shard.slots[slot];
        if (++r.crowded_in_row == full_after && r.count > Region::kInline)
          shard.runs.shrinkToFit(r.overflow, r.overflow_class, r.count - Region::kInline);
        continue;  // full: it keeps what it holds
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
