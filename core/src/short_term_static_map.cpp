#include "stlio/core/short_term_static_map.hpp"

#include <tsl/robin_map.h>

#include <algorithm>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

#include "recent_keys.hpp"
#include "voxel_key.hpp"

namespace stlio {
namespace {
using Recent = RecentKeys<4096>;
}  // namespace

struct ShortTermStaticMap::Impl {
  struct Voxel {
    VoxelKey key;
    int points = 0;      // static points within the lifetime
    int pending = 0;     // points of the scan being added, not yet in `points`
    uint64_t scans = 0;  // which of the live scans gave them (scan sequence mod 64)
  };
  struct Scan {
    double time = 0;
    uint64_t bit = 0;                              // this scan's bit in Voxel::scans
    std::vector<std::pair<uint32_t, int>> counts;  // (slot, points), each voxel once
  };
  bool isStatic(const Voxel& v, const ShortTermStaticMapConfig& c) const {
    return v.points >= c.min_points && __builtin_popcountll(v.scans) >= c.min_scans;
  }
  // Voxels live in stable slots, so a scan's list and the expiry reach them without hashing;
  // the index is asked once per voxel run of a scan, and not even that when `recent` knows it.
  tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> index;
  std::vector<Voxel> voxels;
  std::vector<uint32_t> free_slots;
  uint64_t sequence = 0;
  std::deque<Scan> scans;
  size_t static_voxels = 0;
  size_t refused = 0;
  double inverse = 5.0;

  // The voxel's slot, a new one if there is room, else Recent::kNone.
  uint32_t slotOf(const VoxelKey& k, size_t max_voxels) {
    if (const auto it = index.find(k); it != index.end()) return it->second;
    if (index.size() >= max_voxels) return Recent::kNone;
    uint32_t slot;
    if (free_slots.empty()) {
      slot = static_cast<uint32_t>(voxels.size());
      voxels.emplace_back();
    } else {
      slot = free_slots.back();
      free_slots.pop_back();
    }
    voxels[slot] = Voxel{k, 0, 0, 0};
    index.emplace(k, slot);
    return slot;
  }
};

ShortTermStaticMap::ShortTermStaticMap(const ShortTermStaticMapConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config.voxel_size > 0) || !(config.lifetime_seconds > 0) || !(config.max_range > 0) ||
      config.min_points < 1 || config.max_voxels < 1 || config.min_scans < 1 ||
      config.min_scans > 64 || config.max_voxels >= Recent::kNone)
    throw std::invalid_argument(
        "ShortTermStaticMap: voxel_size, lifetime_seconds, max_range, min_points and max_voxels "
        "must be positive (max_voxels below 2^32 - 1), min_scans in [1, 64]");
  impl_->inverse = 1.0 / config.voxel_size;
}

ShortTermStaticMap::~ShortTermStaticMap() = default;
ShortTermStaticMap::ShortTermStaticMap(ShortTermStaticMap&&) noexcept = default;
ShortTermStaticMap& ShortTermStaticMap::operator=(ShortTermStaticMap&&) noexcept = default;

void ShortTermStaticMap::expire(double now) {
  Impl& m = *impl_;
  while (!m.scans.empty() && m.scans.front().time < now - config_.lifetime_seconds) {
    const Impl::Scan& scan = m.scans.front();
    for (const auto& [slot, n] : scan.counts) {
      Impl::Voxel& v = m.voxels[slot];
      const bool was = m.isStatic(v, config_);
      v.points -= n;
      v.scans &= ~scan.bit;
      if (was && !m.isStatic(v, config_)) --m.static_voxels;
      if (v.points <= 0) {
        m.index.erase(v.key);
        m.free_slots.push_back(slot);
      }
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
  // A scan's count lives in the voxel until the scan is done, and the scan lists each voxel it
  // touched once. Consecutive points mostly share a voxel, and a ring (or column) later the
  // voxel is met again: `recent` answers both without the index.
  const double range2 = config_.max_range * config_.max_range;
  Recent recent;
  for (const Eigen::Vector3d& p : static_points) {
    if (!((p - sensor).squaredNorm() <= range2)) continue;  // also NaN
    const std::optional<VoxelKey> k = voxelKeyOf(p, m.inverse);
    if (!k) continue;
    uint32_t slot = recent.find(*k);
    if (slot == Recent::kNone) {
      slot = m.slotOf(*k, config_.max_voxels);
      if (slot == Recent::kNone) {  // at the cap: the point is refused
        ++m.refused;
        continue;
      }
      recent.put(*k, slot);
    }
    Impl::Voxel& v = m.voxels[slot];
    if (v.pending++ == 0) scan.counts.emplace_back(slot, 0);  // first of this scan
  }
  for (auto& [slot, n] : scan.counts) {
    Impl::Voxel& v = m.voxels[slot];
    const bool was = m.isStatic(v, config_);
    n = v.pending;
    v.pending = 0;
    v.points += n;
    v.scans |= scan.bit;
    if (!was && m.isStatic(v, config_)) ++m.static_voxels;
  }
}

bool ShortTermStaticMap::isStatic(const Eigen::Vector3d& p) const {
  const std::optional<VoxelKey> k = voxelKeyOf(p, impl_->inverse);
  if (!k) return false;
  const auto it = impl_->index.find(*k);
  return it != impl_->index.end() && impl_->isStatic(impl_->voxels[it->second], config_);
}

size_t ShortTermStaticMap::voxelCount() const { return impl_->index.size(); }
size_t ShortTermStaticMap::staticVoxelCount() const { return impl_->static_voxels; }
size_t ShortTermStaticMap::refusedPoints() const { return impl_->refused; }

}  // namespace stlio
