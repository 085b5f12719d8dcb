// Label upsampling.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "stlio/core/label_upsampling.hpp"
#include "stlio/core/stability_classifier.hpp"
#include "stlio/core/voxel_downsample.hpp"

using namespace stlio;
using Eigen::Vector3d;

// ---- Label upsampling ---------------------------------------------------------------------

TEST_CASE("label upsampling: near unstable points a raw point takes the nearest representative") {
  // 1 m voxels along x. Voxel 0 (unstable) holds points only near its +x face, so its kept
  // point is at x = 0.9; voxel 1 (stable) keeps x = 1.5. Voxels 5 and 6 are stable, far from any
  // unstable voxel; voxel 6 keeps x = 6.05, near its -x face.
  const double v = 1.0;
  const std::vector<Vector3d> pts{
      {0.9, 0.5, 0.5},   // 0: kept, voxel 0, unstable
      {1.5, 0.5, 0.5},   // 1: kept, voxel 1, stable
      {1.1, 0.5, 0.5},   // 2: voxel 1, 0.2 from voxel 0's kept point: takes it
      {1.9, 0.5, 0.5},   // 3: voxel 1, nearest its own
      {0.95, 0.5, 0.5},  // 4: voxel 0, nearest its own
      {5.5, 0.5, 0.5},   // 5: kept, voxel 5, stable
      {6.05, 0.5, 0.5},  // 6: kept, voxel 6, stable
      {5.95, 0.5, 0.5},  // 7: voxel 5, 0.1 from voxel 6's point, 0.45 from its own: no unstable
                         //    voxel near, so no search: its own
      {9, 9, 9},         // 8: masked out of the downsampling
  };
  std::vector<uint8_t> mask(pts.size(), 1);
  mask[8] = 0;
  const Downsampled ds = voxelDownsample(pts, v, &mask);
  REQUIRE(ds.kept == std::vector<uint32_t>{0, 1, 5, 6});
  const uint8_t stable = static_cast<uint8_t>(Stability::kStable);
  const uint8_t unstable = static_cast<uint8_t>(Stability::kUnstable);
  const std::vector<uint8_t> classes{unstable, stable, stable, stable};
  const std::vector<int32_t> r = nearestRepresentatives(pts, ds, v, classes, unstable);
  CHECK(r == std::vector<int32_t>{0, 1, 0, 1, 0, 2, 3, 2, -1});
  CHECK(ds.represented_by == std::vector<int32_t>{0, 1, 1, 1, 0, 2, 3, 2, -1});

  SECTION("a point of an unstable voxel nearer a stable neighbour's point takes that one") {
    // Voxel (0, 1, 0), stable, keeps (0.5, 1.05, 0.5), just across the face from (0.5, 0.95,
    // 0.5) in voxel 0, whose own kept point (0.9, 0.5, 0.5) is 0.6 away.
    std::vector<Vector3d> p2(pts);
    p2.push_back(Vector3d(0.5, 1.05, 0.5));  // 9: kept 4
    p2.push_back(Vector3d(0.5, 0.95, 0.5));  // 10: voxel 0
    std::vector<uint8_t> m2(mask);
    m2.resize(p2.size(), 1);
    const Downsampled d2 = voxelDownsample(p2, v, &m2);
    REQUIRE(d2.kept == std::vector<uint32_t>{0, 1, 5, 6, 9});
    REQUIRE(d2.represented_by[10] == 0);
    const std::vector<int32_t> r2 =
        nearestRepresentatives(p2, d2, v, {unstable, stable, stable, stable, stable}, unstable);
    CHECK(r2 == std::vector<int32_t>{0, 1, 0, 1, 0, 2, 3, 2, -1, 4, 4});
  }
  SECTION("with every class the same no point changes hands") {
    const std::vector<int32_t> all_stable =
        nearestRepresentatives(pts, ds, v, std::vector<uint8_t>(4, stable), unstable);
    CHECK(all_stable == ds.represented_by);
    const std::vector<int32_t> all_unstable =
        nearestRepresentatives(pts, ds, v, std::vector<uint8_t>(4, unstable), unstable);
    CHECK(all_unstable == ds.represented_by);
  }
  SECTION("a tie goes to the lower kept index") {
    // Voxel 0 keeps x = 0.75, voxel 1 keeps x = 1.25; the point at x = 1.0 is 0.25 from both.
    const std::vector<Vector3d> t{{0.75, 0.5, 0.5}, {1.25, 0.5, 0.5}, {1.0, 0.5, 0.5}};
    const Downsampled dt = voxelDownsample(t, v);
    REQUIRE(dt.kept == std::vector<uint32_t>{0, 1});
    CHECK(nearestRepresentatives(t, dt, v, {unstable, stable}, unstable)[2] == 0);
    CHECK(nearestRepresentatives(t, dt, v, {stable, unstable}, unstable)[2] == 0);
  }
  SECTION("sizes that do not match the downsampling are rejected") {
    CHECK_THROWS_AS(nearestRepresentatives(pts, ds, v, {stable}, unstable), std::invalid_argument);
    const std::vector<Vector3d> fewer(pts.begin(), pts.end() - 1);
    CHECK_THROWS_AS(nearestRepresentatives(fewer, ds, v, classes, unstable), std::invalid_argument);
  }
}

TEST_CASE("label upsampling with the downsampler's own table gives the same representatives") {
  // Clouds below and above the size from which the downsampler works in two parts (8192), with
  // clustered unstable voxels: every raw point must get the representative the self-built table
  // gives it, and keptAt must find every kept voxel and no other.
  for (const size_t n : {3000u, 40000u}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coord(-6.0, 6.0);
    std::vector<Vector3d> pts(n);
    for (Vector3d& p : pts) p = Vector3d(coord(rng), coord(rng), 0.25 * coord(rng));
    const double v = 0.5;
    VoxelDownsampler downsampler;
    const Downsampled ds = downsampler.run(pts, v);
    const uint8_t stable = static_cast<uint8_t>(Stability::kStable);
    const uint8_t unstable = static_cast<uint8_t>(Stability::kUnstable);
    std::vector<uint8_t> classes(ds.kept.size(), stable);
    for (size_t k = 0; k < ds.kept.size(); ++k)
      if ((pts[ds.kept[k]] - Vector3d(2, -1, 0)).norm() < 2.0) classes[k] = unstable;
    CHECK(nearestRepresentatives(pts, ds, downsampler, classes, unstable) ==
          nearestRepresentatives(pts, ds, v, classes, unstable));
    for (size_t k = 0; k < ds.kept.size(); ++k) {
      const Vector3d& p = pts[ds.kept[k]];
      const auto key = [&](int a) { return static_cast<int32_t>(std::floor(p(a) / v)); };
      REQUIRE(downsampler.keptAt(key(0), key(1), key(2)) == static_cast<int32_t>(k));
    }
    CHECK(downsampler.keptAt(1000, 1000, 1000) == -1);
    CHECK(downsampler.lastVoxel() == v);
    CHECK(downsampler.lastKept() == ds.kept.size());
  }
  SECTION("a downsampler whose last run made another cloud is rejected") {
    const std::vector<Vector3d> a{{0.1, 0.1, 0.1}, {2.1, 0.1, 0.1}};
    VoxelDownsampler downsampler;
    const Downsampled ds = downsampler.run(a, 1.0);
    downsampler.run({{0.1, 0.1, 0.1}}, 1.0);
    const uint8_t unstable = static_cast<uint8_t>(Stability::kUnstable);
    CHECK_THROWS_AS(nearestRepresentatives(a, ds, downsampler, {unstable, unstable}, unstable),
                    std::invalid_argument);
  }
}
