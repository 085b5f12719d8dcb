#include "stlio/core/short_term_static_map.hpp"

#include <tsl/robin_map.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

#include "recent_keys.hpp"
#include "voxel_key.hpp"

namespace stlio {
namespace {
using Recent = RecentKeys<4096>;  // the values: entries of the scan's list
}  // namespace

struct ShortTermStaticMap::Impl {
  // 12 bytes, not 16: with its 12-byte key a bucket of the index takes 28 bytes, not 40.
  struct __attribute__((packed, aligned(4))) Voxel {
    int points = 0;      // static points within the lifetime
    uint64_t scans = 0;  // which of the live scans gave them (scan sequence mod 64)
  };
  static_assert(sizeof(Voxel) == 12, "a packed voxel");
  // A voxel's points in one scan, the voxel as its offset from the scan's sensor voxel (points
  // lie within max_range of the sensor: ShortTermStaticMapConfig::kMaxRangeVoxels), 8 bytes.
  struct Entry {
    int16_t dx = 0, dy = 0, dz = 0;
    uint16_t points = 0;
  };
  struct Scan {
    double time = 0;
    uint64_t bit = 0;  // this scan's bit in Voxel::scans
    VoxelKey base;     // the sensor's voxel
    // A voxel the recent-voxel cache forgot and met again, or with more than 65535 points, has
    // more than one entry.
    std::vector<Entry> counts;
    VoxelKey keyOf(const Entry& e) const {
      return VoxelKey{base.x + e.dx, base.y + e.dy, base.z + e.dz};
    }
  };
  bool isStatic(const Voxel& v, const ShortTermStaticMapConfig& c) const {
    return v.points >= c.min_points && __builtin_popcountll(v.scans) >= c.min_scans;
  }
  // The index holds the voxels themselves. A scan's points are counted per voxel in the scan's
  // own list first (consecutive points mostly share a voxel, and a ring or column later it is
  // met again: `recent` finds its entry), then each voxel is filed with one lookup and later
  // expired with one: a cache miss per voxel and scan where a table of slots beside the index
  // took two.
  tsl::robin_map<VoxelKey, Voxel, VoxelKeyHash> index;
  uint64_t sequence = 0;
  std::deque<Scan> scans;
  size_t static_voxels = 0;
  size_t refused = 0;
  double inverse = 5.0;
};

ShortTermStaticMap::ShortTermStaticMap(const ShortTermStaticMapConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config.voxel_size > 0) || !(config.lifetime_seconds > 0) || !(config.max_range > 0) ||
      config.min_points < 1 || config.max_voxels < 1 || config.min_scans < 1 ||
      config.min_scans > 64 || config.max_voxels >= Recent::kNone)
    throw std::invalid_argument(
        "ShortTermStaticMap: voxel_size, lifetime_seconds, max_range, min_points and max_voxels "
        "must be positive (max_voxels below 2^32 - 1), min_scans in [1, 64]");
  if (!(config.max_range / config.voxel_size <= ShortTermStaticMapConfig::kMaxRangeVoxels))
    throw std::invalid_argument("ShortTermStaticMap: max_range must be at most 32765 voxel_size");
  impl_->inverse = 1.0 / config.voxel_size;
}

ShortTermStaticMap::~ShortTermStaticMap() = default;
ShortTermStaticMap::ShortTermStaticMap(ShortTermStaticMap&&) noexcept = default;
ShortTermStaticMap& ShortTermStaticMap::operator=(ShortTermStaticMap&&) noexcept = default;

void ShortTermStaticMap::expire(double now) {
  Impl& m = *impl_;
  while (!m.scans.empty() && m.scans.front().time < now - config_.lifetime_seconds) {
    const Impl::Scan& scan = m.scans.front();
    for (const Impl::Entry& e : scan.counts) {
      const auto it = m.index.find(scan.keyOf(e));
      if (it == m.index.end()) continue;  // not expected: a listed voxel holds these points
      Impl::Voxel& v = it.value();
      const bool was = m.isStatic(v, config_);
      v.points -= e.points;
      v.scans &= ~scan.bit;
      if (was && !m.isStatic(v, config_)) --m.static_voxels;
      if (v.points <= 0) m.index.erase(it);
    }
    m.scans.pop_front();
  }
}

void ShortTermStaticMap::update(double now, const Eigen::Vector3d& sensor,
                                const std::vector<Eigen::Vector3d>& static_points) {
  Impl& m = *impl_;
  expire(now);
  // A scan stamped before the last (reordered input) expires with it: time order is kept.
  const double time = m.scans.empty() ? now : std::max(now, m.scans.back().time);
  Impl::Scan& scan = m.scans.emplace_back();
  scan.time = time;
  // More than 64 live scans: bits are shared and scans under-counted (voxels look less static).
  scan.bit = uint64_t{1} << (m.sequence++ % 64);
  const std::optional<VoxelKey> base = voxelKeyOf(sensor, m.inverse);
  if (!base) return;  // no point is within range of a sensor off the grid
  scan.base = *base;
  const double range2 = config_.max_range * config_.max_range;
  Recent recent;  // voxel key -> its entry in scan.counts
  for (const Eigen::Vector3d& p : static_points) {
    if (!((p - sensor).squaredNorm() <= range2)) continue;  // also NaN
    const std::optional<VoxelKey> k = voxelKeyOf(p, m.inverse);
    if (!k) continue;
    uint32_t at = recent.find(*k);
    if (at == Recent::kNone || scan.counts[at].points == UINT16_MAX) {
      at = static_cast<uint32_t>(scan.counts.size());
      scan.counts.push_back(Impl::Entry{static_cast<int16_t>(k->x - base->x),
                                        static_cast<int16_t>(k->y - base->y),
                                        static_cast<int16_t>(k->z - base->z), 0});
      recent.put(*k, at);
    }
    ++scan.counts[at].points;
  }
  // Filed in the order first met, so the voxels made before the cap binds are the same as when
  // each point was filed at once; a refused voxel's points are counted and its entry dropped.
  size_t kept = 0;
  for (size_t i = 0; i < scan.counts.size(); ++i) {
    const Impl::Entry e = scan.counts[i];
    const VoxelKey key = scan.keyOf(e);
    auto it = m.index.find(key);
    if (it == m.index.end()) {
      if (m.index.size() >= config_.max_voxels) {
        m.refused += e.points;
        continue;
      }
      it = m.index.emplace(key, Impl::Voxel{}).first;
    }
    Impl::Voxel& v = it.value();
    const bool was = m.isStatic(v, config_);
    v.points += e.points;
    v.scans |= scan.bit;
    if (!was && m.isStatic(v, config_)) ++m.static_voxels;
    scan.counts[kept++] = e;
  }
  scan.counts.resize(kept);
}

bool ShortTermStaticMap::isStatic(const Eigen::Vector3d& p) const {
  const std::optional<VoxelKey> k = voxelKeyOf(p, impl_->inverse);
  if (!k) return false;
  const auto it = impl_->index.find(*k);
  return it != impl_->index.end() && impl_->isStatic(it->second, config_);
}

size_t ShortTermStaticMap::voxelCount() const { return impl_->index.size(); }
size_t ShortTermStaticMap::staticVoxelCount() const { return impl_->static_voxels; }
size_t ShortTermStaticMap::refusedPoints() const { return impl_->refused; }

}  // namespace stlio
