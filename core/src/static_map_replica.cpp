#include <tsl/robin_map.h>

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "point_lists.hpp"
#include "static_map_regions.hpp"
#include "stlio/core/static_map.hpp"

namespace stlio {

using static_map_detail::kMaxLoadFactor;
using static_map_detail::RegionKeyHash;
using static_map_detail::regionOf;
using static_map_detail::snapshotOf;

// The replica holds each region's points as a list in one pool (PointLists): it needs no cell
// mask and no spacing search, only to append, to drop a region and to list it in order.
//
// Its index is split by key hash into eight tables: each doubles on its own, at its own time, so
// a growing map's index grows by an eighth at a step (one table of a map of 400 k regions was
// 12 MB at each doubling, in a long-running daemon a step in its resident memory).
struct StaticMapReplica::Impl {
  using Index = tsl::robin_map<RegionKey, PointLists::List, RegionKeyHash>;
  static constexpr int kTables = 8;
  Impl() { clear(); }
  void clear() {
    for (Index& t : tables) {
      t = Index{};
      t.max_load_factor(kMaxLoadFactor);
    }
  }
  // The top bits of the hash: robin_map places keys by the low ones.
  Index& tableOf(const RegionKey& k) { return tables[RegionKeyHash()(k) >> 61]; }
  std::array<Index, kTables> tables;
  PointLists pool;
  uint64_t version = 0;
  double resolution = 0, removal_voxel = 0;
  size_t points = 0;
};

StaticMapReplica::StaticMapReplica() : impl_(std::make_unique<Impl>()) {}
StaticMapReplica::~StaticMapReplica() = default;
StaticMapReplica::StaticMapReplica(StaticMapReplica&&) noexcept = default;
StaticMapReplica& StaticMapReplica::operator=(StaticMapReplica&&) noexcept = default;

void StaticMapReplica::reset(const MapSnapshot& snapshot) {
  if (!(snapshot.removal_voxel > 0))
    throw std::runtime_error("StaticMapReplica: snapshot without a removal voxel size");
  const double inverse = 1.0 / snapshot.removal_voxel;
  for (const Eigen::Vector3f& p : snapshot.points)
    if (!regionOf(p, inverse))
      throw std::runtime_error("StaticMapReplica: non-finite point in the snapshot");
  // Validated: now replace (the old map's memory goes before the new one is built).
  Impl& m = *impl_;
  m.clear();
  m.pool.reset();
  m.version = snapshot.version;
  m.resolution = snapshot.resolution;
  m.removal_voxel = snapshot.removal_voxel;
  m.points = snapshot.points.size();
  for (const Eigen::Vector3f& p : snapshot.points) {
    const RegionKey k = *regionOf(p, inverse);
    m.pool.append(m.tableOf(k)[k], p);
  }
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
    Impl::Index& table = m.tableOf(k);
    const auto it = table.find(k);
    if (it == table.end()) continue;
    m.points -= m.pool.clear(it.value());
    table.erase(it);
  }
  for (const auto& [k, p] : adds) m.pool.append(m.tableOf(k)[k], p);
  m.points += adds.size();
  m.version = delta.version;
}

MapSnapshot StaticMapReplica::snapshot() const {
  const Impl& m = *impl_;
  std::vector<std::pair<RegionKey, PointLists::List>> regions;
  for (const Impl::Index& t : m.tables) regions.insert(regions.end(), t.begin(), t.end());
  return snapshotOf(std::move(regions), m.points, m.version, m.resolution, m.removal_voxel,
                    [&](const PointLists::List& list, std::vector<Eigen::Vector3f>& out) {
                      m.pool.forEach(list, [&](const Eigen::Vector3f& p) { out.push_back(p); });
                    });
}
uint64_t StaticMapReplica::version() const { return impl_->version; }
size_t StaticMapReplica::size() const { return impl_->points; }

size_t StaticMapReplica::memoryBytes() const {
  const Impl& m = *impl_;
  size_t bytes = m.pool.memoryBytes();
  for (const Impl::Index& t : m.tables)
    bytes += t.bucket_count() * (sizeof(std::pair<RegionKey, PointLists::List>) + 4);
  return bytes;
}

}  // namespace stlio
