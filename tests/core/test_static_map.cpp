// DBSCAN, the short-term static map M_scc and the static map with its delta-fed replica.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "stlio/core/dbscan.hpp"
#include "stlio/core/short_term_static_map.hpp"
#include "stlio/core/static_map.hpp"

using namespace stlio;
using Eigen::Vector3d;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// n points within `spread` of `centre` (a compact blob).
std::vector<Vector3d> blob(const Vector3d& centre, int n, double spread, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.push_back(centre + Vector3d(u(rng), u(rng), u(rng)));
  return out;
}

// DBSCAN by brute force with the documented numbering: clusters are the connected components of
// core points, numbered by their first core point in the input; a border point joins the
// lowest-numbered cluster with a core point within eps (the first cluster to reach it, since
// clusters grow whole one after the other).
std::vector<int32_t> referenceDbscan(const std::vector<Vector3d>& p, double eps, int min_points) {
  const size_t n = p.size();
  const auto finite = [&](size_t i) { return p[i].allFinite(); };
  const auto near = [&](size_t i, size_t j) { return (p[i] - p[j]).squaredNorm() <= eps * eps; };
  std::vector<bool> core(n, false);
  for (size_t i = 0; i < n; ++i) {
    if (!finite(i)) continue;
    int count = 0;
    for (size_t j = 0; j < n; ++j) count += finite(j) && near(i, j);
    core[i] = count >= min_points;
  }
  std::vector<int32_t> id(n, -1);
  int32_t next = 0;
  for (size_t s = 0; s < n; ++s) {
    if (!core[s] || id[s] >= 0) continue;
    std::vector<size_t> stack{s};
    id[s] = next;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      for (size_t j = 0; j < n; ++j)
        if (core[j] && id[j] < 0 && near(i, j)) {
          id[j] = next;
          stack.push_back(j);
        }
    }
    ++next;
  }
  std::vector<int32_t> out(id);
  for (size_t i = 0; i < n; ++i) {
    if (core[i] || !finite(i)) continue;
    for (size_t j = 0; j < n; ++j)
      if (core[j] && near(i, j) && (out[i] < 0 || id[j] < out[i])) out[i] = id[j];
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DBSCAN

TEST_CASE("dbscan: two separated blobs are two clusters and a far point is noise") {
  std::mt19937 rng(7);
  std::vector<Vector3d> a = blob(Vector3d(0, 0, 0), 30, 0.3, rng);
  std::vector<Vector3d> b = blob(Vector3d(10, 0, 0), 30, 0.3, rng);
  std::vector<Vector3d> pts = a;
  pts.insert(pts.end(), b.begin(), b.end());
  pts.push_back(Vector3d(50, 50, 50));
  const Clustering c = dbscan(pts, DbscanConfig{1.0, 3});
  REQUIRE(c.cluster.size() == pts.size());
  CHECK(c.count == 2);
  for (size_t i = 0; i < 30; ++i) CHECK(c.cluster[i] == 0);
  for (size_t i = 30; i < 60; ++i) CHECK(c.cluster[i] == 1);
  CHECK(c.cluster[60] == -1);
}

TEST_CASE("dbscan: clusters are numbered in the order of their first core point") {
  std::mt19937 rng(8);
  const std::vector<Vector3d> a = blob(Vector3d(0, 0, 0), 20, 0.3, rng);
  const std::vector<Vector3d> b = blob(Vector3d(-8, 3, 1), 20, 0.3, rng);
  // A lone point first: it is noise and must not take number 0. Then b's points, then a's,
  // interleaved with a's first core point after b's first.
  std::vector<Vector3d> pts{Vector3d(100, 0, 0)};
  for (int i = 0; i < 20; ++i) {
    pts.push_back(b[i]);
    pts.push_back(a[i]);
  }
  const Clustering c = dbscan(pts, DbscanConfig{1.0, 3});
  CHECK(c.count == 2);
  CHECK(c.cluster[0] == -1);
  for (size_t i = 1; i < pts.size(); i += 2) CHECK(c.cluster[i] == 0);  // b
  for (size_t i = 2; i < pts.size(); i += 2) CHECK(c.cluster[i] == 1);  // a
  const Clustering again = dbscan(pts, DbscanConfig{1.0, 3});
  CHECK(again.cluster == c.cluster);
}

TEST_CASE(
    "dbscan: a border point joins the first cluster that reaches it and does not merge them") {
  // min_points 4: the point at x = 0 has itself, -0.9 and 0.9 within eps 1: not core, so the two
  // groups stay apart, and it belongs to whichever comes first in the input.
  const std::vector<Vector3d> left{{-1.3, 0, 0}, {-1.2, 0, 0}, {-1.1, 0, 0}, {-0.9, 0, 0}};
  const std::vector<Vector3d> right{{0.9, 0, 0}, {1.1, 0, 0}, {1.2, 0, 0}, {1.3, 0, 0}};
  const Vector3d border(0, 0, 0);
  SECTION("left first, border point first of all") {
    std::vector<Vector3d> pts{border};
    pts.insert(pts.end(), left.begin(), left.end());
    pts.insert(pts.end(), right.begin(), right.end());
    const Clustering c = dbscan(pts, DbscanConfig{1.0, 4});
    CHECK(c.count == 2);
    CHECK(c.cluster[0] == 0);
    for (size_t i = 1; i <= 4; ++i) CHECK(c.cluster[i] == 0);
    for (size_t i = 5; i <= 8; ++i) CHECK(c.cluster[i] == 1);
  }
  SECTION("right first, border point last") {
    std::vector<Vector3d> pts(right);
    pts.insert(pts.end(), left.begin(), left.end());
    pts.push_back(border);
    const Clustering c = dbscan(pts, DbscanConfig{1.0, 4});
    CHECK(c.count == 2);
    for (size_t i = 0; i < 4; ++i) CHECK(c.cluster[i] == 0);
    for (size_t i = 4; i < 8; ++i) CHECK(c.cluster[i] == 1);
    CHECK(c.cluster[8] == 0);
  }
}

TEST_CASE("dbscan: non-finite points are noise and do not disturb the others") {
  std::mt19937 rng(9);
  std::vector<Vector3d> pts = blob(Vector3d(1, 1, 1), 10, 0.2, rng);
  pts.insert(pts.begin() + 3, Vector3d(kNaN, 1, 1));
  pts.insert(pts.begin() + 6, Vector3d(1, kInf, 1));
  pts.push_back(Vector3d(-kInf, -kInf, -kInf));
  const Clustering c = dbscan(pts, DbscanConfig{1.0, 3});  // the blob's diagonal is 0.7
  CHECK(c.count == 1);
  for (size_t i = 0; i < pts.size(); ++i) CHECK(c.cluster[i] == (pts[i].allFinite() ? 0 : -1));
  const Clustering only_bad = dbscan({Vector3d(kNaN, kNaN, kNaN), Vector3d(kNaN, 0, 0)}, {1.0, 1});
  CHECK(only_bad.count == 0);
  CHECK(only_bad.cluster == std::vector<int32_t>{-1, -1});
}

TEST_CASE("dbscan: matches a brute-force DBSCAN on clumpy random points, across cell borders") {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> centre(-6.0, 6.0);
  std::uniform_int_distribution<int> size(1, 12);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Vector3d> pts;
    for (int b = 0; b < 40; ++b) {
      const std::vector<Vector3d> more =
          blob(Vector3d(centre(rng), centre(rng), centre(rng) * 0.2), size(rng), 0.6, rng);
      pts.insert(pts.end(), more.begin(), more.end());
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    for (const DbscanConfig config :
         {DbscanConfig{0.5, 4}, DbscanConfig{0.8, 3}, DbscanConfig{0.3, 1}}) {
      const std::vector<int32_t> expected = referenceDbscan(pts, config.eps, config.min_points);
      const Clustering c = dbscan(pts, config);
      CHECK(c.cluster == expected);
      CHECK(c.count == 1 + *std::max_element(expected.begin(), expected.end()));
    }
  }
}

TEST_CASE("dbscan: rejects a non-positive eps or min_points") {
  const std::vector<Vector3d> pts{Vector3d::Zero()};
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{0.0, 3}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{-1.0, 3}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{kNaN, 3}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{1.0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{1.0, -2}), std::invalid_argument);
  CHECK_NOTHROW(dbscan({}, DbscanConfig{1.0, 1}));
}

// ---------------------------------------------------------------------------------------------
// Short-term static map M_scc

namespace {

// k points inside the 0.2 m voxel (5, 5, 0), spread a little within it.
std::vector<Vector3d> inVoxel(int k) {
  std::vector<Vector3d> out;
  for (int i = 0; i < k; ++i) out.push_back(Vector3d(1.02 + 0.015 * i, 1.05, 0.1));
  return out;
}
const Vector3d kSensor = Vector3d::Zero();
const Vector3d kProbe(1.1, 1.1, 0.1);  // same voxel, a point never added

}  // namespace

TEST_CASE(
    "short-term static map: a voxel is static only after min_points points from min_scans scans") {
  SECTION("many points from one scan do not make it static") {
    ShortTermStaticMap m(ShortTermStaticMapConfig{0.2, 2.0, 5, 5, 40.0, 1000});
    m.update(0.0, kSensor, inVoxel(12));  // 12 points, one scan
    CHECK_FALSE(m.isStatic(kProbe));
    CHECK(m.voxelCount() == 1);
    for (int s = 1; s <= 3; ++s) {
      m.update(0.1 * s, kSensor, inVoxel(1));
      CHECK_FALSE(m.isStatic(kProbe));  // 2, 3, 4 scans
    }
    m.update(0.4, kSensor, inVoxel(1));  // the fifth scan
    CHECK(m.isStatic(kProbe));
    CHECK(m.staticVoxelCount() == 1);
    CHECK_FALSE(m.isStatic(kProbe + Vector3d(0.2, 0, 0)));  // the next voxel is not
  }
  SECTION("many scans with too few points do not make it static") {
    ShortTermStaticMap m(ShortTermStaticMapConfig{0.2, 2.0, 8, 3, 40.0, 1000});
    for (int s = 0; s < 7; ++s) {
      m.update(0.1 * s, kSensor, inVoxel(1));
      CHECK_FALSE(m.isStatic(kProbe));  // up to 7 points from 7 scans
      CHECK(m.staticVoxelCount() == 0);
    }
    m.update(0.7, kSensor, inVoxel(1));
    CHECK(m.isStatic(kProbe));
    CHECK(m.staticVoxelCount() == 1);
    CHECK(m.voxelCount() == 1);
  }
}

TEST_CASE("short-term static map: a scan's points expire whole after the lifetime") {
  const double lifetime = 2.0;
  ShortTermStaticMap m(ShortTermStaticMapConfig{0.2, lifetime, 5, 5, 40.0, 1000});
  for (int s = 0; s < 5; ++s) m.update(0.1 * s, kSensor, inVoxel(3));  // scans at 0 .. 0.4
  REQUIRE(m.isStatic(kProbe));
  const double t = 0.4;                          // static from here
  m.update(0.0 + lifetime - 0.01, kSensor, {});  // 1.99: every scan is still live
  CHECK(m.isStatic(kProbe));
  CHECK(m.voxelCount() == 1);
  m.update(0.0 + lifetime + 0.01, kSensor, {});  // 2.01: only the scan at 0 is gone
  CHECK_FALSE(m.isStatic(kProbe));               // 12 points but from 4 scans
  CHECK(m.staticVoxelCount() == 0);
  CHECK(m.voxelCount() == 1);
  m.update(t + lifetime + 0.01, kSensor, {});  // 2.41: all gone
  CHECK_FALSE(m.isStatic(kProbe));
  CHECK(m.voxelCount() == 0);
  CHECK(m.staticVoxelCount() == 0);

  SECTION("expire() alone drops them too") {
    ShortTermStaticMap e(ShortTermStaticMapConfig{0.2, lifetime, 5, 5, 40.0, 1000});
    for (int s = 0; s < 5; ++s) e.update(0.1 * s, kSensor, inVoxel(3));
    e.expire(t + lifetime + 0.01);
    CHECK(e.voxelCount() == 0);
    CHECK_FALSE(e.isStatic(kProbe));
  }
}

TEST_CASE(
    "short-term static map: points beyond max_range of the sensor and non-finite points are not "
    "kept") {
  ShortTermStaticMap m(ShortTermStaticMapConfig{0.2, 2.0, 1, 1, 10.0, 1000});
  m.update(0.0, Vector3d::Zero(),
           {Vector3d(15, 0, 0), Vector3d(0, -10.5, 0), Vector3d(kNaN, 0, 0), Vector3d(kInf, 0, 0)});
  CHECK(m.voxelCount() == 0);
  CHECK_FALSE(m.isStatic(Vector3d(15, 0, 0)));
  // The range is from the sensor, not the origin: from (20, 0, 0) the point at 15 is 5 m away.
  m.update(0.1, Vector3d(20, 0, 0), {Vector3d(15.1, 0.1, 0.1), Vector3d(0.1, 0.1, 0.1)});
  CHECK(m.voxelCount() == 1);
  CHECK(m.isStatic(Vector3d(15.1, 0.1, 0.1)));
  CHECK_FALSE(m.isStatic(Vector3d(0.1, 0.1, 0.1)));  // 20 m from that sensor
  CHECK_FALSE(m.isStatic(Vector3d(kNaN, 0, 0)));
}

TEST_CASE("short-term static map: points needing a voxel beyond max_voxels are refused and counted") {
  ShortTermStaticMap m(ShortTermStaticMapConfig{0.2, 2.0, 1, 1, 40.0, 3});
  std::vector<Vector3d> five;
  for (int i = 0; i < 5; ++i) five.push_back(Vector3d(0.1 + 0.2 * i, 0.1, 0.1));  // 5 voxels
  m.update(0.0, kSensor, five);
  CHECK(m.voxelCount() == 3);
  CHECK(m.refusedPoints() == 2);
  for (int i = 0; i < 3; ++i) CHECK(m.isStatic(five[i]));
  for (int i = 3; i < 5; ++i) CHECK_FALSE(m.isStatic(five[i]));
  m.update(0.1, kSensor, five);  // the 3 known voxels still take points, the 2 others are refused
  CHECK(m.voxelCount() == 3);
  CHECK(m.refusedPoints() == 4);
  m.update(10.0, kSensor, {five[4]});  // everything expired: room again
  CHECK(m.voxelCount() == 1);
  CHECK(m.refusedPoints() == 4);
  CHECK(m.isStatic(five[4]));
}

TEST_CASE("short-term static map: rejects bad configuration") {
  const auto make = [](auto&& edit) {
    ShortTermStaticMapConfig c;
    edit(c);
    return ShortTermStaticMap(c);
  };
  CHECK_NOTHROW(make([](ShortTermStaticMapConfig&) {}));
  CHECK_THROWS_AS(make([](auto& c) { c.voxel_size = 0; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.voxel_size = kNaN; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.lifetime_seconds = 0; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.lifetime_seconds = -1; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.max_range = 0; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.min_points = 0; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.min_scans = 0; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.min_scans = 65; }), std::invalid_argument);
  CHECK_NOTHROW(make([](auto& c) { c.min_scans = 64; }));
  CHECK_THROWS_AS(make([](auto& c) { c.max_voxels = 0; }), std::invalid_argument);
}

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

TEST_CASE("static map: one point per resolution cell, the first seen") {
  StaticMap map;  // 0.05 m cells, 0.2 m regions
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
  StaticMap map;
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
