// The static map with its delta-fed replica.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "stlio/core/static_map.hpp"

#include <tbb/task_arena.h>

#include "static_mapping_test_helpers.hpp"

using namespace stlio;
using namespace stlio::static_mapping_test;
using Eigen::Vector3d;

// ---------------------------------------------------------------------------------------------
// Static map and replica

namespace {

void requireSameSnapshot(const MapSnapshot& a, const MapSnapshot& b) {
  REQUIRE(a.version == b.version);
  CHECK(a.removal_voxel == b.removal_voxel);
  CHECK(a.resolution == b.resolution);  // the deltas carry it too
  REQUIRE(a.points.size() == b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) REQUIRE(a.points[i] == b.points[i]);
}

// A sequence of scans over a 4 m cube around the origin (negative coordinates included): static
// points, every third point a copy of a recent one shifted by less than a cell (a duplicate for
// the map to drop), and from the fourth scan on a few dynamic points that clear regions.
struct Scans {
  std::vector<std::vector<Vector3d>> statics, dynamics;
};

Scans randomScans(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0), tiny(0.0, 0.004);
  Scans s;
  for (int k = 0; k < n; ++k) {
    std::vector<Vector3d> st, dy;
    for (int i = 0; i < 400; ++i) {
      Vector3d p(u(rng), u(rng), u(rng));
      if (i % 3 == 2) p = st[i - 1] + Vector3d(tiny(rng), tiny(rng), tiny(rng));
      st.push_back(p);
    }
    if (k % 5 == 4) st.push_back(Vector3d(kNaN, 0, 0));
    if (k >= 3)
      for (int i = 0; i < 15; ++i) dy.push_back(s.statics[k - 2][i * 7]);  // clears old regions
    s.statics.push_back(st);
    s.dynamics.push_back(dy);
  }
  return s;
}

}  // namespace

TEST_CASE("static map: a replica fed every delta holds exactly the map's snapshot") {
  const Scans scans = randomScans(30, 11);
  StaticMap map;
  StaticMapReplica replica;
  size_t removed = 0, added = 0;
  for (size_t k = 0; k < scans.statics.size(); ++k) {
    const MapDelta d = map.update(scans.statics[k], scans.dynamics[k]);
    CHECK(d.version == k + 1);
    CHECK(d.removal_voxel == 0.2);
    removed += d.removed.size();
    added += d.added.size();
    replica.apply(d);
    CHECK(replica.version() == map.version());
    CHECK(replica.size() == map.size());
    requireSameSnapshot(replica.snapshot(), map.snapshot());
  }
  CHECK(removed > 0);         // the sequence does exercise removals
  CHECK(added > map.size());  // ... and re-adds into cleared regions
  // Duplicates within a cell were dropped: fewer points than finite inputs.
  size_t finite_inputs = 0;
  for (const auto& st : scans.statics) finite_inputs += st.size() - (st.back().allFinite() ? 0 : 1);
  CHECK(added < finite_inputs);

  SECTION("a late joiner starts from a snapshot and follows the later deltas") {
    StaticMapReplica late;
    late.reset(map.snapshot());
    requireSameSnapshot(late.snapshot(), map.snapshot());
    const Scans more = randomScans(10, 12);
    for (size_t k = 0; k < more.statics.size(); ++k) {
      const MapDelta d = map.update(more.statics[k], more.dynamics[k]);
      late.apply(d);
      replica.apply(d);
    }
    CHECK(late.version() == 40);
    requireSameSnapshot(late.snapshot(), map.snapshot());
    requireSameSnapshot(replica.snapshot(), map.snapshot());
  }

  SECTION("a replica can start from the map's unordered copy as well") {
    const MapSnapshot copy = map.unorderedCopy();
    const MapSnapshot canonical = map.snapshot();
    CHECK(copy.version == canonical.version);
    CHECK(copy.removal_voxel == canonical.removal_voxel);
    REQUIRE(copy.points.size() == canonical.points.size());
    CHECK(copy.points != canonical.points);  // not sorted: the test would show nothing
    StaticMapReplica late;
    late.reset(copy);
    requireSameSnapshot(late.snapshot(), canonical);
    const Scans more = randomScans(10, 14);
    for (size_t k = 0; k < more.statics.size(); ++k)
      late.apply(map.update(more.statics[k], more.dynamics[k]));
    requireSameSnapshot(late.snapshot(), map.snapshot());
  }
}

TEST_CASE("static map: a version gap throws and leaves the replica unchanged") {
  const Scans scans = randomScans(6, 13);
  StaticMap map;
  StaticMapReplica replica;
  std::vector<MapDelta> deltas;
  for (size_t k = 0; k < scans.statics.size(); ++k)
    deltas.push_back(map.update(scans.statics[k], scans.dynamics[k]));
  for (size_t k = 0; k < 3; ++k) replica.apply(deltas[k]);
  const MapSnapshot before = replica.snapshot();
  REQUIRE(before.version == 3);
  CHECK_THROWS_AS(replica.apply(deltas[4]), std::runtime_error);  // delta 4 lost
  requireSameSnapshot(replica.snapshot(), before);
  CHECK(replica.size() == before.points.size());
  CHECK_THROWS_AS(replica.apply(deltas[2]), std::runtime_error);  // applied twice
  requireSameSnapshot(replica.snapshot(), before);
  MapDelta other_voxel = deltas[3];
  other_voxel.removal_voxel = 0.1;
  CHECK_THROWS_AS(replica.apply(other_voxel), std::runtime_error);
  requireSameSnapshot(replica.snapshot(), before);
  MapDelta broken = deltas[3];
  broken.added.push_back(Eigen::Vector3f(std::nanf(""), 0, 0));
  CHECK_THROWS_AS(replica.apply(broken), std::runtime_error);
  requireSameSnapshot(replica.snapshot(), before);
  // After all that, the right delta still applies.
  replica.apply(deltas[3]);
  replica.apply(deltas[4]);
  replica.apply(deltas[5]);
  requireSameSnapshot(replica.snapshot(), map.snapshot());
  // A snapshot without a removal voxel cannot start a replica.
  CHECK_THROWS_AS(replica.reset(MapSnapshot{}), std::runtime_error);
  requireSameSnapshot(replica.snapshot(), map.snapshot());
}

namespace {
// The cells alone (min_spacing 0): 0.05 m cells, 0.2 m regions.
StaticMapConfig cellsOnly() {
  StaticMapConfig c;
  c.min_spacing = 0;
  return c;
}
}  // namespace

TEST_CASE("static map: one point per resolution cell, the first seen") {
  StaticMap map(cellsOnly());
  const MapDelta d = map.update(
      {Vector3d(0.01, 0.01, 0.01), Vector3d(0.04, 0.04, 0.04), Vector3d(0.06, 0.01, 0.01),
       Vector3d(-0.01, -0.01, -0.01), Vector3d(-0.04, -0.02, -0.03)},
      {});
  REQUIRE(d.added.size() == 3);
  CHECK(d.added[0] == Eigen::Vector3f(0.01f, 0.01f, 0.01f));
  CHECK(d.added[1] == Eigen::Vector3f(0.06f, 0.01f, 0.01f));  // the next cell along x
  CHECK(d.added[2] == Eigen::Vector3f(-0.01f, -0.01f, -0.01f));
  CHECK(map.size() == 3);
  const MapDelta again = map.update({Vector3d(0.02, 0.03, 0.0), Vector3d(kNaN, 0, 0)}, {});
  CHECK(again.added.empty());  // the cell is taken, across updates too
  CHECK(again.removed.empty());
  CHECK(again.version == 2);  // versions advance even when nothing changed
  CHECK(map.size() == 3);
}

TEST_CASE("static map: a dynamic point clears only its own removal region") {
  StaticMap map(cellsOnly());
  std::vector<Vector3d> grid;  // one point per 0.05 m cell over x, y in [-0.4, 0.4), z = 0.01
  for (int i = -8; i < 8; ++i)
    for (int j = -8; j < 8; ++j) grid.push_back(Vector3d(0.025 + 0.05 * i, 0.025 + 0.05 * j, 0.01));
  map.update(grid, {});
  REQUIRE(map.size() == 256);                                       // 16 regions of 4 x 4 points
  const MapDelta d = map.update({}, {Vector3d(0.19, 0.01, 0.15)});  // region (0, 0, 0)
  REQUIRE(d.removed.size() == 1);
  CHECK(d.removed[0] == RegionKey{0, 0, 0});
  CHECK(map.size() == 256 - 16);
  const MapSnapshot s = map.snapshot();
  for (const Eigen::Vector3f& p : s.points)
    CHECK_FALSE((p.x() >= 0 && p.x() < 0.2 && p.y() >= 0 && p.y() < 0.2));
  // A neighbour just across the region face survives.
  CHECK(std::count_if(s.points.begin(), s.points.end(), [](const Eigen::Vector3f& p) {
          return (p - Eigen::Vector3f(0.225f, 0.025f, 0.01f)).norm() < 1e-5f;
        }) == 1);
  // A dynamic point where the map holds nothing removes nothing.
  CHECK(map.update({}, {Vector3d(5, 5, 5), Vector3d(0.1, 0.1, 0.1)}).removed.empty());
  // In one update the clearing comes first: a static point of the cleared region is kept.
  const MapDelta both = map.update({Vector3d(-0.1, -0.1, 0.01)}, {Vector3d(-0.15, -0.15, 0.1)});
  CHECK(both.removed == std::vector<RegionKey>{RegionKey{-1, -1, 0}});
  CHECK(both.added.size() == 1);
  CHECK(map.size() == 256 - 32 + 1);
}

TEST_CASE("static map: points beyond max_points are refused and counted") {
  StaticMap map(StaticMapConfig{0.05, 0.2, 3});
  const MapDelta d = map.update({Vector3d(0.01, 0, 0), Vector3d(0.11, 0, 0), Vector3d(0.21, 0, 0),
                                 Vector3d(0.31, 0, 0), Vector3d(0.41, 0, 0)},
                                {});
  CHECK(d.added.size() == 3);
  CHECK(map.size() == 3);
  CHECK(map.refusedPoints() == 2);
}

TEST_CASE("static map: rejects a resolution or removal voxel out of range") {
  const auto make = [](double resolution, double removal) {
    return StaticMap(StaticMapConfig{resolution, removal, 1000});
  };
  CHECK_NOTHROW(make(0.05, 0.05));
  CHECK_NOTHROW(make(0.05, 0.1));
  CHECK_NOTHROW(make(0.05, 0.15));
  CHECK_NOTHROW(make(0.05, 0.2));
  CHECK_THROWS_AS(make(0.0, 0.2), std::invalid_argument);
  CHECK_THROWS_AS(make(-0.05, -0.2), std::invalid_argument);
  CHECK_THROWS_AS(make(kNaN, 0.2), std::invalid_argument);
  CHECK_THROWS_AS(make(0.05, 0.25), std::invalid_argument);   // 5 x
  CHECK_THROWS_AS(make(0.05, 0.125), std::invalid_argument);  // 2.5 x
  CHECK_THROWS_AS(make(0.05, 0.025), std::invalid_argument);  // 0.5 x
  CHECK_THROWS_AS(make(0.05, 0.0), std::invalid_argument);
}

TEST_CASE("static map: one point per cell, the first seen, when a scan returns to a region late") {
  // The update remembers recent regions in a small cache; a region evicted from it and met again
  // later in the same scan must keep the cells it already took.
  StaticMap map;  // 0.05 m cells, 0.2 m regions
  std::vector<Vector3d> scan;
  for (int pass = 0; pass < 2; ++pass)
    for (int x = 0; x < 60; ++x)
      for (int y = 0; y < 60; ++y)  // 3600 regions per pass, more than the cache holds
        scan.emplace_back(0.2 * x + 0.01 + 0.06 * pass, 0.2 * y + 0.01, 0.01);
  const MapDelta d = map.update(scan, {});
  REQUIRE(d.added.size() == scan.size());  // the second pass lands in the next cell along x
  // In input order within each stripe of 0.8 m along x, the stripes by shard: 0, 2, 1, 3.
  std::vector<Vector3d> in_fill_order;
  for (int shard : {0, 2, 1, 3})
    for (const Vector3d& p : scan)
      if (static_cast<int>(std::floor(p.x() / 0.8)) % 4 == shard) in_fill_order.push_back(p);
  REQUIRE(in_fill_order.size() == scan.size());
  for (size_t i = 0; i < scan.size(); ++i) CHECK(d.added[i] == in_fill_order[i].cast<float>());
  std::vector<Vector3d> again;
  for (const Vector3d& p : scan) again.push_back(p + Vector3d(0.001, 0.001, 0.001));
  CHECK(map.update(again, {}).added.empty());
  CHECK(map.size() == scan.size());
}

TEST_CASE("static map: memoryBytes follows the points, in the map and in its replica") {
  StaticMap map(cellsOnly());
  StaticMapReplica replica;
  const size_t empty = map.memoryBytes();
  std::vector<Vector3d> points;
  for (int x = 0; x < 100; ++x)
    for (int y = 0; y < 100; ++y)
      points.push_back(Vector3d(x * 0.05 + 0.01, y * 0.05 + 0.01, 0.01));
  replica.apply(map.update(points, {}));
  REQUIRE(map.size() == 10000);
  const size_t full = map.memoryBytes();
  // At least the points themselves, and not more than a few times their size.
  CHECK(full - empty >= 10000 * sizeof(Eigen::Vector3f));
  CHECK(full - empty < 8 * 10000 * sizeof(Eigen::Vector3f));
  CHECK(replica.memoryBytes() >= 10000 * sizeof(Eigen::Vector3f));
  CHECK(replica.memoryBytes() < 8 * 10000 * sizeof(Eigen::Vector3f));

  // Dynamic points over the whole patch remove every region. The replica frees their points;
  // the map keeps its regions' slots and point runs for the regions that fill later (reused:
  // the next test), so what it holds grows only by its free lists, a few bytes per region freed.
  const size_t replica_full = replica.memoryBytes();
  replica.apply(map.update({}, points));
  CHECK(map.size() == 0);
  // 625 regions of 16 points freed: per region a slot and a run, per block an index, on free
  // lists that may have doubled.
  CHECK(map.memoryBytes() < full + 2 * (2 * 625 + 625) * sizeof(uint32_t));
  CHECK(replica.memoryBytes() < replica_full - 10000 * sizeof(Eigen::Vector3f));
}

TEST_CASE("static map: regions cleared and refilled over and over reuse their memory") {
  // A busy street: passers-by clear regions that later scans fill again. Neither the map nor its
  // replica may grow with the number of times that happens.
  StaticMap map(cellsOnly());
  StaticMapReplica replica;
  std::vector<Vector3d> points, walker;
  for (int x = 0; x < 100; ++x)
    for (int y = 0; y < 100; ++y)
      points.push_back(Vector3d(x * 0.05 + 0.01, y * 0.05 + 0.01, 0.01));
  for (int x = 0; x < 10; ++x) walker.push_back(Vector3d(x * 0.2 + 0.1, 1.1, 0.1));  // 10 regions
  std::vector<size_t> map_bytes, replica_bytes;
  for (int round = 0; round < 20; ++round) {
    replica.apply(map.update(points, {}));
    REQUIRE(map.size() == 10000);
    replica.apply(map.update({}, walker));
    REQUIRE(map.size() == 10000 - 10 * 16);  // 16 points per region
    REQUIRE(replica.size() == map.size());
    map_bytes.push_back(map.memoryBytes());
    replica_bytes.push_back(replica.memoryBytes());
  }
  for (int round = 1; round < 20; ++round) {
    CHECK(map_bytes[round] == map_bytes[0]);
    CHECK(replica_bytes[round] == replica_bytes[0]);
  }
  requireSameSnapshot(replica.snapshot(), map.snapshot());
}

TEST_CASE("static map: regions of up to 64 points keep them in the order added") {
  // 0.05 m cells in 0.2 m regions: up to 64 points a region. Two regions filled in turn, one
  // point per scan each, in a scrambled cell order; then one is cleared and filled again while
  // the other keeps its points. The snapshot lists each region's points in the order added.
  StaticMap map(cellsOnly());
  StaticMapReplica replica;
  const auto cellPoint = [](int region_x, int cell) {
    const int c = (cell * 37) % 64;  // every cell once, not in storage order
    return Vector3d(region_x * 0.2 + (c / 16) * 0.05 + 0.01, (c / 4 % 4) * 0.05 + 0.01,
                    (c % 4) * 0.05 + 0.01);
  };
  std::vector<Eigen::Vector3f> first, second;
  for (int cell = 0; cell < 64; ++cell) {
    replica.apply(map.update({cellPoint(0, cell), cellPoint(1, cell)}, {}));
    first.push_back(cellPoint(0, cell).cast<float>());
    second.push_back(cellPoint(1, cell).cast<float>());
  }
  REQUIRE(map.size() == 128);
  const auto expect = [&](const std::vector<Eigen::Vector3f>& a,
                          const std::vector<Eigen::Vector3f>& b) {
    std::vector<Eigen::Vector3f> both = a;
    both.insert(both.end(), b.begin(), b.end());
    const MapSnapshot s = map.snapshot();
    REQUIRE(s.points.size() == both.size());
    for (size_t i = 0; i < both.size(); ++i) REQUIRE(s.points[i] == both[i]);
    requireSameSnapshot(replica.snapshot(), s);
  };
  expect(first, second);

  replica.apply(map.update({}, {Vector3d(0.1, 0.1, 0.1)}));  // clears region 0 only
  REQUIRE(map.size() == 64);
  first.clear();
  for (int cell = 0; cell < 30; ++cell) {
    replica.apply(map.update({cellPoint(0, 63 - cell)}, {}));
    first.push_back(cellPoint(0, 63 - cell).cast<float>());
  }
  REQUIRE(map.size() == 94);
  expect(first, second);
}

TEST_CASE("static map: a point in a free cell stays out when a kept point is within min_spacing") {
  StaticMap map;  // 0.05 m cells, 0.2 m regions, min_spacing 0.05
  const MapDelta d = map.update({Vector3d(0.04, 0.01, 0.01),    // kept
                                 Vector3d(0.06, 0.01, 0.01),    // next cell, 0.02 m away: out
                                 Vector3d(0.101, 0.01, 0.01),   // 0.061 m away: kept
                                 Vector3d(0.21, 0.01, 0.01),    // next region, 0.109 away: kept
                                 Vector3d(0.19, 0.012, 0.01)},  // 0.02 m across the region face
                                {});
  REQUIRE(d.added.size() == 3);
  CHECK(d.added[0] == Eigen::Vector3f(0.04f, 0.01f, 0.01f));
  CHECK(d.added[1] == Eigen::Vector3f(0.101f, 0.01f, 0.01f));
  CHECK(d.added[2] == Eigen::Vector3f(0.21f, 0.01f, 0.01f));
  CHECK(map.crowdedPoints() == 2);
  // Across a region corner (the diagonal neighbour region) and across updates.
  CHECK(map.update({Vector3d(0.99, 0.99, 0.99)}, {}).added.size() == 1);  // region (4, 4, 4)
  CHECK(map.update({Vector3d(1.01, 1.01, 1.01)}, {}).added.empty());      // (5, 5, 5), 0.035 m
  CHECK(map.crowdedPoints() == 3);
  // A removed region no longer crowds: its space is free again.
  map.update({}, {Vector3d(0.9, 0.9, 0.9)});
  CHECK(map.update({Vector3d(1.01, 1.01, 1.01)}, {}).added.size() == 1);

  // Every point kept out has a kept point within min_spacing, and kept points are at least that
  // far apart: noisy samples of a plane, seen over and over (regions never full).
  StaticMapConfig never_full;
  never_full.full_after = 0;
  StaticMap plane(never_full);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Vector3d> all;
  size_t after_first = 0;
  for (int scan = 0; scan < 20; ++scan) {
    std::vector<Vector3d> pts;
    for (int i = 0; i < 5000; ++i) pts.push_back(Vector3d(u(rng), u(rng), noise(rng)));
    plane.update(pts, {});
    all.insert(all.end(), pts.begin(), pts.end());
    if (scan == 0) after_first = plane.size();
  }
  const MapSnapshot s = plane.snapshot();
  for (size_t i = 0; i < s.points.size(); ++i)
    for (size_t j = i + 1; j < s.points.size(); ++j)
      REQUIRE((s.points[i] - s.points[j]).norm() >= 0.05f * (1 - 1e-6f));
  for (size_t i = 0; i < all.size(); i += 37) {
    float nearest = 1e9f;
    for (const Eigen::Vector3f& q : s.points)
      nearest = std::min(nearest, (q - all[i].cast<float>()).norm());
    REQUIRE(nearest < 0.05f * std::sqrt(3.0f));  // within the cell diagonal, or the spacing
  }
  // The map saturates: the cells alone would keep adding the noise's tails.
  StaticMap cells(cellsOnly());
  for (size_t i = 0; i < all.size(); i += 5000)
    cells.update(std::vector<Vector3d>(all.begin() + i, all.begin() + i + 5000), {});
  INFO("spacing: " << after_first << " after one scan, " << plane.size()
                   << " after 20; cells: " << cells.size());
  CHECK(plane.size() < 0.6 * cells.size());
}

TEST_CASE("static map: a region that keeps crowding points out is full and takes no more") {
  // A noisy plane (2 cm) seen 300 times: never full, the map keeps gaining points in the noise
  // band; with full regions it stops, and still covers what it was offered.
  StaticMapConfig never_full;
  never_full.full_after = 0;
  StaticMap full, never(never_full);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  size_t full_at_100 = 0, never_at_100 = 0;
  std::vector<Vector3d> late;  // offered after the map filled up
  for (int scan = 0; scan < 300; ++scan) {
    std::vector<Vector3d> pts;
    for (int i = 0; i < 500; ++i) pts.push_back(Vector3d(u(rng), u(rng), 0.1 + noise(rng)));
    full.update(pts, {});
    never.update(pts, {});
    if (scan == 99) {
      full_at_100 = full.size();
      never_at_100 = never.size();
    }
    if (scan >= 100) late.insert(late.end(), pts.begin(), pts.begin() + 5);
  }
  INFO("full " << full_at_100 << " -> " << full.size() << ", never full " << never_at_100 << " -> "
               << never.size() << ", refused as full " << full.fullRegionPoints());
  CHECK(full.fullRegionPoints() > 0);
  CHECK(never.fullRegionPoints() == 0);
  CHECK(full.size() - full_at_100 < 0.5 * (never.size() - never_at_100));
  // Nearly every late point has a kept point within the cell diagonal.
  const MapSnapshot s = full.snapshot();
  size_t covered = 0;
  for (const Vector3d& p : late) {
    float nearest = 1e9f;
    for (const Eigen::Vector3f& q : s.points)
      nearest = std::min(nearest, (q - p.cast<float>()).norm());
    covered += nearest < 0.05f * std::sqrt(3.0f);
  }
  CHECK(covered >= 0.99 * late.size());
  // A DYNAMIC point clears a full region: it takes points again.
  const Vector3d probe(0.5, 0.5, 0.1);
  full.update({}, {probe});
  CHECK(full.update({probe}, {}).added.size() == 1);
}

TEST_CASE("static map: min_spacing must lie in [0, removal_voxel]") {
  StaticMapConfig c;
  c.min_spacing = 0.2;
  CHECK_NOTHROW(StaticMap(c));
  c.min_spacing = 0.21;
  CHECK_THROWS_AS(StaticMap(c), std::invalid_argument);
  c.min_spacing = -0.01;
  CHECK_THROWS_AS(StaticMap(c), std::invalid_argument);
  c.min_spacing = kNaN;
  CHECK_THROWS_AS(StaticMap(c), std::invalid_argument);
  c.min_spacing = 0.05;
  c.full_after = 256;
  CHECK_THROWS_WITH(StaticMap(c), Catch::Contains("full_after must be at most 255, got 256"));
}

TEST_CASE("static map: the spacing search is well defined far from the origin") {
  // Region keys near voxelKeyOf's 2^30 limit times 4 cells pass 32 bits (UBSan checks it).
  StaticMap map;
  const MapDelta d = map.update({Vector3d(2.1e8, -2.1e8, 5), Vector3d(2.1e8 + 64, -2.1e8, 5)}, {});
  CHECK(d.added.size() == 2);  // 64 m apart (floats there are 16 m apart)
  CHECK(map.update({Vector3d(2.1e8, -2.1e8, 5)}, {}).added.empty());
}

TEST_CASE("static map: spacing and removals work across the index's blocks and stripes") {
  // The map indexes its 0.2 m regions in blocks of 4 x 4 x 4 (0.8 m), and fills the blocks'
  // stripes along x in the order of their shard (stripe mod 4): 0, 2, 1, 3. x = 0.799 lies in
  // region 3 (block 0, shard 0), 0.801 in region 4 (block 1, shard 1); -0.799 in region -4
  // (block -1, shard 3), -0.801 in region -5 (block -2, shard 2).
  StaticMap map;
  StaticMapReplica replica;
  MapDelta d = map.update({Vector3d(-0.799, -0.799, -0.799), Vector3d(-0.801, -0.801, -0.801),
                           Vector3d(0.801, 0.01, 0.01), Vector3d(0.799, 0.01, 0.01)},
                          {});
  // Each pair lies 0.0035 / 0.002 m apart: the point of the shard filled first is kept.
  REQUIRE(d.added.size() == 2);
  CHECK(d.added[0] == Eigen::Vector3f(0.799f, 0.01f, 0.01f));
  CHECK(d.added[1] == Eigen::Vector3f(-0.801f, -0.801f, -0.801f));
  CHECK(map.crowdedPoints() == 2);
  replica.apply(d);
  // Clearing the only region of block -2 frees the block; its neighbour in block -1 then keeps
  // a point, and a point in the freed block's space is kept again.
  d = map.update({Vector3d(-0.799, -0.799, -0.799), Vector3d(-0.85, -0.85, -0.85)},
                 {Vector3d(-0.9, -0.9, -0.9)});
  REQUIRE(d.removed.size() == 1);
  CHECK(d.removed[0] == RegionKey{-5, -5, -5});
  REQUIRE(d.added.size() == 2);
  CHECK(d.added[0] == Eigen::Vector3f(-0.85f, -0.85f, -0.85f));  // shard 2 before shard 3
  CHECK(map.size() == 3);
  replica.apply(d);
  requireSameSnapshot(replica.snapshot(), map.snapshot());
  // A removal in a region the map never held changes nothing.
  d = map.update({}, {Vector3d(-3.3, 5.1, -0.1)});
  CHECK(d.removed.empty());
  CHECK(map.size() == 3);
}

TEST_CASE("static map: the points of an update are filled the same on one thread as on two") {
  const Scans scans = randomScans(12, 21);
  StaticMap two, one;
  tbb::task_arena single(1);
  for (size_t k = 0; k < scans.statics.size(); ++k) {
    const MapDelta a = two.update(scans.statics[k], scans.dynamics[k]);
    MapDelta b;
    single.execute([&] { b = one.update(scans.statics[k], scans.dynamics[k]); });
    REQUIRE(a.added == b.added);
    REQUIRE(a.removed.size() == b.removed.size());
  }
  requireSameSnapshot(two.snapshot(), one.snapshot());
}
