#include "stlio/core/short_term_static_map.hpp"

#include <tsl/robin_map.h>

#include <algorithm>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

#include "voxel_key.hpp"

namespace stlio {

struct ShortTermStaticMap::Impl {
  struct Scan {
    double time = 0;
    uint64_t bit = 0;                              // this scan's bit in Voxel::scans
    std::vector<std::pair<VoxelKey, int>> counts;  // each voxel once
  };
  struct Voxel {
    int points = 0;      // static points within the lifetime
    int pending = 0;     // points of the scan being added, not yet in `points`
    uint64_t scans = 0;  // which of the live scans gave them (scan sequence mod 64)
  };
  bool isStatic(const Voxel& v, const ShortTermStaticMapConfig& c) const {
    return v.points >= c.min_points && __builtin_popcountll(v.scans) >= c.min_scans;
  }
  tsl::robin_map<VoxelKey, Voxel, VoxelKeyHash> live;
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
      config.min_scans > 64)
    throw std::invalid_argument(
        "ShortTermStaticMap: voxel_size, lifetime_seconds, max_range, min_points and max_voxels "
        "must be positive, min_scans in [1, 64]");
  impl_->inverse = 1.0 / config.voxel_size;
}

ShortTermStaticMap::~ShortTermStaticMap() = default;
ShortTermStaticMap::ShortTermStaticMap(ShortTermStaticMap&&) noexcept = default;
ShortTermStaticMap& ShortTermStaticMap::operator=(ShortTermStaticMap&&) noexcept = default;

void ShortTermStaticMap::expire(double now) {
  Impl& m = *impl_;
  while (!m.scans.empty() && m.scans.front().time < now - config_.lifetime_seconds) {
    const Impl::Scan& scan = m.scans.front();
    for (const auto& [key, n] : scan.counts) {
      const auto it = m.live.find(key);
      const bool was = m.isStatic(it->second, config_);
      Impl::Voxel v = it->second;
      v.points -= n;
      v.scans &= ~scan.bit;
      if (was && !m.isStatic(v, config_)) --m.static_voxels;
      if (v.points <= 0)
        m.live.erase(it);
      else
        it.value() = v;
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
  // One lookup per point (none for a run of points in one voxel): the scan's count lives in the
  // voxel until the scan is done, and the scan lists each voxel it touched once.
  const double range2 = config_.max_range * config_.max_range;
  std::optional<VoxelKey> last;
  Impl::Voxel* voxel = nullptr;
  for (const Eigen::Vector3d& p : static_points) {
    if (!((p - sensor).squaredNorm() <= range2)) continue;  // also NaN
    const std::optional<VoxelKey> k = voxelKeyOf(p, m.inverse);
    if (!k) continue;
    if (!last || !(*last == *k)) {
      last = k;
      auto it = m.live.find(*k);
      if (it == m.live.end() && m.live.size() < config_.max_voxels)
        it = m.live.emplace(*k, Impl::Voxel{}).first;
      // Valid until the next insertion, i.e. the next voxel; none at the cap (points refused).
      voxel = it == m.live.end() ? nullptr : &it.value();
      if (voxel && voxel->pending == 0) scan.counts.emplace_back(*k, 0);  // first of this scan
    }
    if (voxel)
      ++voxel->pending;
    else
      ++m.refused;
  }
  for (auto& [key, n] : scan.counts) {
    Impl::Voxel& v = m.live.find(key).value();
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
  const auto it = impl_->live.find(*k);
  return it != impl_->live.end() && impl_->isStatic(it->second, config_);
}

size_t ShortTermStaticMap::voxelCount() const { return impl_->live.size(); }
size_t ShortTermStaticMap::staticVoxelCount() const { return impl_->static_voxels; }
size_t ShortTermStaticMap::refusedPoints() const { return impl_->refused; }

}  // namespace stlio
