// The spatial consistency check on hand-made clouds. The 4-D test is not run here: its per-point
// verdict is set by hand on the downsampled points, which is what the stage receives from it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "stlio/core/point_label.hpp"
#include "stlio/core/spatial_consistency.hpp"
#include "stlio/core/voxel_downsample.hpp"

#include "static_mapping_test_helpers.hpp"

using namespace stlio;
using namespace stlio::static_mapping_test;
using Eigen::Vector3d;

// ---- spatialConsistencyCheck on hand-made clouds ------------------------------------------

namespace {

// A cloud downsampled at kVoxel, each raw point labelled by its own voxel's kept point (no
// upsampling), the verdict per kept point from `rule` on its position.
struct Cloud {
  std::vector<Vector3d> raw, ds_world;
  std::vector<int32_t> source;
  std::vector<Stability> stability;
};

Cloud cloudOf(const std::vector<Vector3d>& raw,
              const std::function<Stability(const Vector3d&)>& rule) {
  Cloud c;
  c.raw = raw;
  const Downsampled ds = voxelDownsample(raw, kVoxel);
  c.source = ds.represented_by;
  for (uint32_t k : ds.kept) {
    c.ds_world.push_back(raw[k]);
    c.stability.push_back(rule(raw[k]));
  }
  return c;
}

SpatialConsistencyResult check(const Cloud& c, const ShortTermStaticMap& scc,
                               const SpatialConsistencyConfig& config = {}) {
  return spatialConsistencyCheck(c.raw, c.source, c.ds_world, c.stability, scc, config);
}

// Points on a grid of `step` filling the box [lo, hi], both ends included (hi - lo a multiple of
// step).
std::vector<Vector3d> grid(const Vector3d& lo, const Vector3d& hi, double step) {
  std::vector<Vector3d> out;
  const Eigen::Array3i n = ((hi - lo) / step).array().round().cast<int>() + 1;
  for (int i = 0; i < n(0); ++i)
    for (int j = 0; j < n(1); ++j)
      for (int k = 0; k < n(2); ++k) out.push_back(lo + step * Vector3d(i, j, k));
  return out;
}

std::vector<Vector3d> join(std::vector<Vector3d> a, const std::vector<Vector3d>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const auto kUnstableAll = [](const Vector3d&) { return Stability::kUnstable; };

int countLabel(const SpatialConsistencyResult& r, uint8_t l) {
  return static_cast<int>(std::count(r.labels.begin(), r.labels.end(), l));
}

}  // namespace

TEST_CASE("spatial consistency: a compact unstable cluster unknown to M_scc is DYNAMIC") {
  const ShortTermStaticMap empty;
  const Cloud c = cloudOf(grid(Vector3d(1, 1, 0.2), Vector3d(1.8, 1.8, 1.0), 0.1), kUnstableAll);
  const SpatialConsistencyResult r = check(c, empty);
  REQUIRE(r.clusters.size() == 1);
  CHECK(r.clusters[0].verdict == ClusterVerdict::kDynamic);
  CHECK(r.clusters[0].raw_points == static_cast<int>(c.raw.size()));
  CHECK(r.clusters[0].static_share == 0.0);
  CHECK((r.clusters[0].min - Vector3d(1, 1, 0.2)).norm() < 1e-9);
  CHECK((r.clusters[0].max - Vector3d(1.8, 1.8, 1.0)).norm() < 1e-9);
  CHECK(countLabel(r, kDynamic) == static_cast<int>(c.raw.size()));
  CHECK(r.noise_points == 0);

  SECTION("the same cluster over voxels M_scc holds static is a false positive: STATIC") {
    ShortTermStaticMap scc;
    for (int s = 0; s < 5; ++s) scc.update(0.1 * s, Vector3d::Zero(), c.raw);
    const SpatialConsistencyResult fp = check(c, scc);
    REQUIRE(fp.clusters.size() == 1);
    CHECK(fp.clusters[0].verdict == ClusterVerdict::kFalsePositive);
    CHECK(fp.clusters[0].static_share == 1.0);
    CHECK(countLabel(fp, kStatic) == static_cast<int>(c.raw.size()));
  }
  SECTION("with the check disabled unstable points are DYNAMIC as they are") {
    SpatialConsistencyConfig off;
    off.enabled = false;
    const Cloud lone = cloudOf({Vector3d(5, 5, 5)}, kUnstableAll);
    const SpatialConsistencyResult r2 = check(lone, empty, off);
    CHECK(r2.labels == std::vector<uint8_t>{kDynamic});
    CHECK(r2.clusters.empty());
  }
}

TEST_CASE("spatial consistency: a confirmed object takes in its UNRELIABLE neighbours") {
  // A moving box (unstable), its front seen for the first time (no history: UNRELIABLE) 0.2 m
  // ahead of it, and an unrelated unreliable patch 3 m away.
  const std::vector<Vector3d> box = grid(Vector3d(1, 1, 0.2), Vector3d(1.8, 1.8, 1.0), 0.1);
  const std::vector<Vector3d> front = grid(Vector3d(2.0, 1, 0.2), Vector3d(2.2, 1.8, 1.0), 0.1);
  const std::vector<Vector3d> far = grid(Vector3d(5, 1, 0.2), Vector3d(5.4, 1.8, 1.0), 0.1);
  const Cloud c = cloudOf(join(join(box, front), far), [](const Vector3d& p) {
    return p.x() < 1.9 ? Stability::kUnstable : Stability::kUnreliable;
  });
  const auto labelsOf = [&](const SpatialConsistencyResult& r, size_t from, size_t n) {
    return std::vector<uint8_t>(r.labels.begin() + long(from), r.labels.begin() + long(from + n));
  };
  const ShortTermStaticMap empty;
  SpatialConsistencyConfig config;
  // The downsampled box and front (0.5 m voxels) are 0.5 m apart, on the grid; not 0.5 itself:
  // whether 0.5 <= 0.5 holds then depends on the last bit of the grid's arithmetic (FMA or not).
  config.grow_distance = 0.6;
  const SpatialConsistencyResult r = check(c, empty, config);
  REQUIRE(r.clusters.size() == 1);
  CHECK(r.clusters[0].verdict == ClusterVerdict::kDynamic);
  CHECK(labelsOf(r, 0, box.size()) == std::vector<uint8_t>(box.size(), kDynamic));
  CHECK(labelsOf(r, box.size(), front.size()) == std::vector<uint8_t>(front.size(), kDynamic));
  CHECK(labelsOf(r, box.size() + front.size(), far.size()) ==
        std::vector<uint8_t>(far.size(), kUnreliable));
  CHECK(r.grown_points == static_cast<int>(front.size()));

  SECTION("not where M_scc holds the neighbours static") {
    ShortTermStaticMap scc;
    for (int s = 0; s < 5; ++s) scc.update(0.1 * s, Vector3d::Zero(), front);
    const SpatialConsistencyResult k = check(c, scc, config);
    CHECK(labelsOf(k, box.size(), front.size()) == std::vector<uint8_t>(front.size(), kUnreliable));
    CHECK(k.grown_points == 0);
  }
  SECTION("off (0), or a negative value left unresolved, grows nothing") {
    for (double off : {0.0, -1.0}) {
      config.grow_distance = off;
      const SpatialConsistencyResult k = check(c, empty, config);
      CHECK(labelsOf(k, box.size(), front.size()) ==
            std::vector<uint8_t>(front.size(), kUnreliable));
    }
  }
}

TEST_CASE(
    "spatial consistency: an isolated unstable downsampled point labels its raw points "
    "UNRELIABLE") {
  // A stable floor, one of its kept points unstable: all raw points it labels become UNRELIABLE
  // and are counted as noise; the rest stay STATIC.
  const std::vector<Vector3d> floor = grid(Vector3d(0, 0, 0.01), Vector3d(4, 4, 0.01), 0.1);
  const Cloud c = cloudOf(floor, [](const Vector3d& p) {  // the kept point of voxel (4, 4, 0)
    return p.x() >= 2 && p.x() < 2.5 && p.y() >= 2 && p.y() < 2.5 ? Stability::kUnstable
                                                                  : Stability::kStable;
  });
  REQUIRE(std::count(c.stability.begin(), c.stability.end(), Stability::kUnstable) == 1);
  const SpatialConsistencyResult r = check(c, ShortTermStaticMap{});
  int in_voxel = 0;
  for (size_t i = 0; i < c.raw.size(); ++i) {
    const bool mine = c.stability[static_cast<size_t>(c.source[i])] == Stability::kUnstable;
    in_voxel += mine;
    CHECK(r.labels[i] == (mine ? kUnreliable : kStatic));
  }
  CHECK(in_voxel == 25);  // the 5 x 5 grid points of that 0.5 m voxel
  CHECK(r.noise_points == in_voxel);
  CHECK(r.clusters.empty());
}

TEST_CASE("spatial consistency: an oversized or elongated cluster is rejected, UNRELIABLE") {
  const ShortTermStaticMap empty;
  SECTION("box volume above max_box_volume: a floor and a wall, 10 x 10 x 5 m (500 m^3)") {
    const Cloud c = cloudOf(join(grid(Vector3d(0, 0, 0), Vector3d(10, 10, 0), 0.2),
                                 grid(Vector3d(0, 0, 0.1), Vector3d(10, 0, 5), 0.2)),
                            kUnstableAll);
    const SpatialConsistencyResult r = check(c, empty);
    REQUIRE(r.clusters.size() == 1);
    CHECK(r.clusters[0].verdict == ClusterVerdict::kTooLarge);
    CHECK(countLabel(r, kUnreliable) == static_cast<int>(c.raw.size()));
    // Rejected on shape before M_scc is asked: static there, still not STATIC.
    ShortTermStaticMap scc;
    for (int s = 0; s < 5; ++s) scc.update(0.1 * s, Vector3d::Zero(), c.raw);
    const SpatialConsistencyResult known = check(c, scc);
    REQUIRE(known.clusters.size() == 1);
    CHECK(known.clusters[0].verdict == ClusterVerdict::kTooLarge);
    CHECK(known.clusters[0].static_share > 0.99);
    CHECK(countLabel(known, kUnreliable) == static_cast<int>(c.raw.size()));
  }
  SECTION("longest edge over the middle one above max_elongation: an 8 m long, 0.6 m high strip") {
    const Cloud c = cloudOf(grid(Vector3d(0, 0, 0.2), Vector3d(8, 0, 0.8), 0.05), kUnstableAll);
    const SpatialConsistencyResult r = check(c, empty);
    REQUIRE(r.clusters.size() == 1);
    CHECK(r.clusters[0].verdict == ClusterVerdict::kElongated);  // 8 / 0.6, volume 0.005 m^3
    CHECK(countLabel(r, kUnreliable) == static_cast<int>(c.raw.size()));
    SpatialConsistencyConfig lenient;
    lenient.max_elongation = 15;
    CHECK(check(c, empty, lenient).clusters[0].verdict == ClusterVerdict::kDynamic);
  }
  SECTION("more raw points than max_cluster_points") {
    const Cloud c = cloudOf(grid(Vector3d(1, 1, 1), Vector3d(1.9, 1.9, 1.9), 0.1), kUnstableAll);
    SpatialConsistencyConfig config;
    config.max_cluster_points = 999;
    REQUIRE(c.raw.size() == 1000);
    CHECK(check(c, empty, config).clusters[0].verdict == ClusterVerdict::kTooLarge);
    config.max_cluster_points = 1000;
    CHECK(check(c, empty, config).clusters[0].verdict == ClusterVerdict::kDynamic);
  }
}

TEST_CASE(
    "spatial consistency: a cluster of fewer raw points than min_cluster_points is UNRELIABLE") {
  const ShortTermStaticMap empty;
  // Four points in four 0.5 m voxels, within DBSCAN's eps of each other: a cluster of 4 raw points.
  std::vector<Vector3d> raw{{0.1, 0.1, 0.1}, {0.6, 0.1, 0.1}, {0.1, 0.6, 0.1}, {0.1, 0.1, 0.6}};
  const SpatialConsistencyResult small = check(cloudOf(raw, kUnstableAll), empty);
  REQUIRE(small.clusters.size() == 1);
  CHECK(small.clusters[0].raw_points == 4);
  CHECK(small.clusters[0].verdict == ClusterVerdict::kTooSmall);
  CHECK(small.labels == std::vector<uint8_t>(4, kUnreliable));
  CHECK(small.noise_points == 0);          // a cluster, just too small: not noise
  raw.push_back(Vector3d(0.3, 0.3, 0.3));  // a fifth raw point in the first voxel
  const SpatialConsistencyResult five = check(cloudOf(raw, kUnstableAll), empty);
  REQUIRE(five.clusters.size() == 1);
  CHECK(five.clusters[0].raw_points == 5);
  CHECK(five.clusters[0].verdict == ClusterVerdict::kDynamic);
  CHECK(five.labels == std::vector<uint8_t>(5, kDynamic));
}

TEST_CASE(
    "spatial consistency: points without a downsampled point are FILTERED; sizes must agree") {
  const Cloud c = cloudOf(grid(Vector3d(0, 0, 0), Vector3d(1, 1, 0.5), 0.1), kUnstableAll);
  std::vector<int32_t> source = c.source;
  source[3] = -1;
  const SpatialConsistencyResult r =
      spatialConsistencyCheck(c.raw, source, c.ds_world, c.stability, ShortTermStaticMap{}, {});
  CHECK(r.labels[3] == kFiltered);
  CHECK(countLabel(r, kFiltered) == 1);
  std::vector<int32_t> short_source(c.source.begin(), c.source.end() - 1);
  CHECK_THROWS_AS(spatialConsistencyCheck(c.raw, short_source, c.ds_world, c.stability,
                                          ShortTermStaticMap{}, {}),
                  std::invalid_argument);
  std::vector<Stability> short_stability(c.stability.begin(), c.stability.end() - 1);
  CHECK_THROWS_AS(spatialConsistencyCheck(c.raw, c.source, c.ds_world, short_stability,
                                          ShortTermStaticMap{}, {}),
                  std::invalid_argument);
}

// The downsampler gives non-finite points no representative, but direct callers may pass one
// with a source: it must not join a cluster (its NaN would poison the box and every shape test).
TEST_CASE("spatial consistency: a non-finite raw point is FILTERED even with a source") {
  Cloud c = cloudOf(join(grid(Vector3d(0, 0, 0), Vector3d(10, 10, 0), 0.2),
                         grid(Vector3d(0, 0, 0.1), Vector3d(10, 0, 5), 0.2)),
                    kUnstableAll);
  c.raw.insert(c.raw.begin(), Vector3d(kNaN, 0, 0));
  c.source.insert(c.source.begin(), 0);
  const SpatialConsistencyResult r = check(c, ShortTermStaticMap{});
  CHECK(r.labels[0] == kFiltered);
  REQUIRE(r.clusters.size() == 1);
  CHECK(r.clusters[0].raw_points == static_cast<int>(c.raw.size()) - 1);
  CHECK(r.clusters[0].verdict == ClusterVerdict::kTooLarge);
  CHECK(countLabel(r, kDynamic) == 0);
}
