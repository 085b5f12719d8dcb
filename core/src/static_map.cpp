#include "stlio/core/static_map.hpp"

#include <tsl/robin_map.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "voxel_key.hpp"

namespace stlio {
namespace {

struct RegionKeyHash {
  size_t operator()(const RegionKey& k) const noexcept {
    return VoxelKeyHash()(VoxelKey{k.x, k.y, k.z});
  }
};

struct Region {
  uint64_t cells = 0;  // occupied resolution cells (map side only), bit (x * n + y) * n + z
  std::vector<Eigen::Vector3f> points;
};
using Regions = tsl::robin_map<RegionKey, Region, RegionKeyHash>;

// Keys come from the float point as stored and sent, so map and replica always agree.
std::optional<RegionKey> regionOf(const Eigen::Vector3f& p, double inverse) {
  const std::optional<VoxelKey> k = voxelKeyOf(p.cast<double>(), inverse);
  if (!k) return std::nullopt;
  return RegionKey{k->x, k->y, k->z};
}

bool keyLess(const RegionKey& a, const RegionKey& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

MapSnapshot snapshotOf(const Regions& regions, uint64_t version, double resolution,
                       double removal_voxel) {
  std::vector<RegionKey> keys;
  keys.reserve(regions.size());
  size_t points = 0;
  for (const auto& [key, region] : regions) {
    keys.push_back(key);
    points += region.points.size();
  }
  std::sort(keys.begin(), keys.end(), keyLess);
  MapSnapshot s;
  s.version = version;
  s.resolution = resolution;
  s.removal_voxel = removal_voxel;
  s.points.reserve(points);
  for (const RegionKey& k : keys) {
    const std::vector<Eigen::Vector3f>& pts = regions.find(k)->second.points;
    s.points.insert(s.points.end(), pts.begin(), pts.end());
  }
  return s;
}

}  // namespace

struct StaticMap::Impl {
  Regions regions;
  uint64_t version = 0;
  size_t points = 0;
  size_t refused = 0;
  int cells_per_edge = 4;
  double inverse_resolution = 20.0, inverse_region = 5.0;
};

StaticMap::StaticMap(const StaticMapConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  const double ratio = config.removal_voxel / config.resolution;
  const long n = std::lround(ratio);
  if (!(config.resolution > 0) || !(std::abs(ratio - n) < 1e-6) || n < 1 || n > 4)
    throw std::invalid_argument(
        "StaticMap: removal_voxel must be 1 to 4 times the resolution, got " +
        std::to_string(config.removal_voxel) + " and " + std::to_string(config.resolution));
  impl_->cells_per_edge = static_cast<int>(n);
  impl_->inverse_resolution = 1.0 / config.resolution;
  impl_->inverse_region = 1.0 / config.removal_voxel;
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
    const auto it = m.regions.find(*k);
    if (it == m.regions.end()) continue;
    m.points -= it->second.points.size();
    m.regions.erase(it);
    delta.removed.push_back(*k);
  }
  const int n = m.cells_per_edge;
  // Raw points come in scan order, so neighbours mostly share a region: remember the last one.
  std::optional<RegionKey> last;
  Region* region = nullptr;
  for (const Eigen::Vector3d& p : static_points) {
    const Eigen::Vector3f f = p.cast<float>();
    const std::optional<RegionKey> k = regionOf(f, m.inverse_region);
    if (!k) continue;
    if (!last || !(*last == *k)) {
      last = k;
      auto it = m.regions.find(*k);
      // At the cap no new region is made: memory stays bounded (its points are refused below).
      if (it == m.regions.end() && m.points < config_.max_points)
        it = m.regions.emplace(*k, Region{}).first;
      // Values move when the map grows: fetched again per region.
      region = it == m.regions.end() ? nullptr : &it.value();
    }
    if (!region) {
      ++m.refused;
      continue;
    }
    // The cell within the region, from the same float point the replica sees.
    const Eigen::Vector3d local =
        f.cast<double>() * m.inverse_resolution - Eigen::Vector3d(k->x, k->y, k->z) * double(n);
    int bit = 0;
    for (int a = 0; a < 3; ++a)
      bit = bit * n + std::clamp(static_cast<int>(std::floor(local(a))), 0, n - 1);
    const uint64_t cell = uint64_t{1} << bit;
    if (region->cells & cell) continue;
    if (m.points >= config_.max_points) {
      ++m.refused;
      continue;
    }
    region->cells |= cell;
    region->points.push_back(f);
    ++m.points;
    delta.added.push_back(f);
  }
  return delta;
}

MapSnapshot StaticMap::snapshot() const {
  return snapshotOf(impl_->regions, impl_->version, config_.resolution, config_.removal_voxel);
}
uint64_t StaticMap::version() const { return impl_->version; }
size_t StaticMap::size() const { return impl_->points; }
size_t StaticMap::refusedPoints() const { return impl_->refused; }

struct StaticMapReplica::Impl {
  Regions regions;
  uint64_t version = 0;
  double resolution = 0, removal_voxel = 0;
  size_t points = 0;
};

StaticMapReplica::StaticMapReplica() : impl_(std::make_unique<Impl>()) {}
StaticMapReplica::~StaticMapReplica() = default;

void StaticMapReplica::reset(const MapSnapshot& snapshot) {
  if (!(snapshot.removal_voxel > 0))
    throw std::runtime_error("StaticMapReplica: snapshot without a removal voxel size");
  Impl fresh;
  fresh.version = snapshot.version;
  fresh.resolution = snapshot.resolution;
  fresh.removal_voxel = snapshot.removal_voxel;
  const double inverse = 1.0 / snapshot.removal_voxel;
  for (const Eigen::Vector3f& p : snapshot.points) {
    const std::optional<RegionKey> k = regionOf(p, inverse);
    if (!k) throw std::runtime_error("StaticMapReplica: non-finite point in the snapshot");
    fresh.regions[*k].points.push_back(p);
    ++fresh.points;
  }
  *impl_ = std::move(fresh);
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
    m.points -= it->second.points.size();
    m.regions.erase(it);
  }
  for (const auto& [k, p] : adds) m.regions[k].points.push_back(p);
  m.points += adds.size();
  m.version = delta.version;
}

MapSnapshot StaticMapReplica::snapshot() const {
  return snapshotOf(impl_->regions, impl_->version, impl_->resolution, impl_->removal_voxel);
}
uint64_t StaticMapReplica::version() const { return impl_->version; }
size_t StaticMapReplica::size() const { return impl_->points; }

}  // namespace stlio
