#pragma once
// The static map: world-frame points at `resolution` (one kept point per cell of that edge, the
// first seen, and none within `min_spacing` of a kept one), fed with STATIC points only. A region
// that later proves dynamic (a DYNAMIC point falls in it) loses every point it holds: regions are
// voxels of `removal_voxel` edge, an integer multiple (1 to 4) of the resolution, so a region's
// cells fit one 64-bit occupancy mask and a point costs one hash lookup (none when it falls in the
// same region as the point before).
//
// Every update returns a delta (points added, regions removed, version) that a consumer applies
// with StaticMapReplica to hold exactly the same map; snapshot() gives the whole map at once.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace stlio {

struct StaticMapConfig {
  double resolution = 0.05;      // m: a point in a cell that already holds one is dropped
  double removal_voxel = 0.2;    // m: edge of the regions a DYNAMIC point clears, 1-4 x resolution
  size_t max_points = 50000000;  // hard cap (about 1.2 GB): further points are refused, counted
  // m: a point whose cell is free still stays out when a kept point lies closer than this (up to
  // float rounding). The cells alone let a surface fill layer after layer as the noise's tails
  // reach the cells beside it, so the map of a place kept growing the longer it was seen (60 s of
  // street_walk VLP-16: 2.43 M points with the cells alone, 1.09 M with the spacing). A point
  // offered and not kept has a kept point within max(spacing, cell diagonal). 0: the cells
  // alone. At most removal_voxel (the search stays within a few regions).
  double min_spacing = 0.05;
  // A region is full once this many points in a row, offered for one of its free cells, were
  // crowded out by min_spacing: it then takes no more points (until a DYNAMIC point clears it).
  // Keeping any point with no kept one within the spacing fills a surface ever more slowly,
  // like random sequential adsorption: a place seen for half an hour kept gaining points in its
  // noise band (600 s of a static street: +12 % from 300 to 600 s). 0: never full; at most 255;
  // unused without min_spacing.
  uint32_t full_after = 64;
};

struct RegionKey {
  int32_t x = 0, y = 0, z = 0;  // floor(p / removal_voxel)
  bool operator==(const RegionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct MapDelta {
  uint64_t version = 0;                // the map's version after this delta: previous + 1
  double resolution = 0;               // m, the map's cell edge (informative: one point per cell)
  double removal_voxel = 0;            // m, edge of the removed regions
  std::vector<RegionKey> removed;      // applied first: every point in these regions goes
  std::vector<Eigen::Vector3f> added;  // then these are added
};

// A full copy: the points in a canonical order (regions sorted by key, within a region in the
// order they were added, which map and replica share), and the version.
struct MapSnapshot {
  uint64_t version = 0;
  double resolution = 0, removal_voxel = 0;
  std::vector<Eigen::Vector3f> points;
};

class StaticMap {
 public:
  // Throws std::invalid_argument unless resolution > 0, removal_voxel / resolution is 1, 2, 3
  // or 4, 0 <= min_spacing <= removal_voxel, and full_after <= 255.
  explicit StaticMap(const StaticMapConfig& config = {});
  ~StaticMap();
  StaticMap(StaticMap&&) noexcept;
  StaticMap& operator=(StaticMap&&) noexcept;

  // One scan: clears the regions of `dynamic_points`, then adds `static_points` (world frame).
  // Non-finite points are skipped. Returns what changed, version incremented even when nothing did.
  // Uses two TBB tasks: the map is filled in stripes along x, two at a time (static_map.cpp), so
  // "first seen" is input order within a stripe; the result does not depend on the thread count.
  MapDelta update(const std::vector<Eigen::Vector3d>& static_points,
                  const std::vector<Eigen::Vector3d>& dynamic_points);

  MapSnapshot snapshot() const;
  // The same points, grouped by region in storage order instead of sorted (each region's in the
  // order added): a plain copy, for StaticMapReplica::reset, which needs no more; half the time
  // of snapshot(), which sorts.
  MapSnapshot unorderedCopy() const;
  uint64_t version() const;
  size_t size() const;
  size_t refusedPoints() const;     // at the cap, ever
  size_t crowdedPoints() const;     // kept out by min_spacing (their cell was free), ever
  size_t fullRegionPoints() const;  // offered to a full region's free cells (full_after), ever
  size_t memoryBytes() const;       // heap held (an estimate from capacities), O(regions)
  const StaticMapConfig& config() const { return config_; }

 private:
  struct Impl;
  StaticMapConfig config_;
  std::unique_ptr<Impl> impl_;
};

// The consumer's side: rebuilds the map from deltas alone. apply() throws std::runtime_error on
// a version gap (a lost delta) or a change of removal voxel, leaving the replica unchanged;
// reset() starts over from a snapshot (a late joiner) or from StaticMap::unorderedCopy(): any
// order in which each region's points keep the order they were added in.
class StaticMapReplica {
 public:
  StaticMapReplica();
  ~StaticMapReplica();
  StaticMapReplica(StaticMapReplica&&) noexcept;
  StaticMapReplica& operator=(StaticMapReplica&&) noexcept;
  void reset(const MapSnapshot& snapshot);
  void apply(const MapDelta& delta);
  MapSnapshot snapshot() const;  // same canonical order as StaticMap::snapshot()
  uint64_t version() const;
  size_t size() const;
  size_t memoryBytes() const;  // heap held (an estimate from capacities), O(regions)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
