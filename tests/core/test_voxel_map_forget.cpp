// The long-term map forgets what passing objects leave: leaves fed by fewer than confirm_scans
// scans that have had no point for forget_after scans, and voxels left with nothing; surfaces
// seen scan after scan, or confirmed once, stay.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"
#include "test_voxel_map_scene.hpp"

using namespace stlio;
using namespace stlio::voxel_map_test;

namespace {

const Eigen::Vector3d kSensor(3, 0.5, 1.2);

PointWithCov at(const Eigen::Vector3d& p) {
  return {p, rangeBearingCovariance(p - kSensor, kRangeSigma, kBearingSigma)};
}

// A few points of the floor z = 0.3 of voxel (0, 0, 0), at other places each scan.
std::vector<PointWithCov> floorScan(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::vector<PointWithCov> out;
  for (int i = 0; i < 9; ++i) out.push_back(measure({u(rng), u(rng), 0.3}, kSensor, rng));
  return out;
}

// A walker standing on the floor: a vertical sheet x = 0.3 from z = 0.55 up into voxel (0, 0, 1).
std::vector<PointWithCov> walker(std::mt19937& rng) {
  return rectangle(0, 0.3, {0.3, 0.55}, {0.7, 1.9}, 0.05, kSensor, rng);
}

bool matchesWalker(const VoxelMap& map) {
  for (const double z : {0.75, 1.5}) {
    const std::optional<PlaneMatch> m = map.match(at({0.31, 0.4, z}));
    if (m && std::abs(m->plane.normal.x()) > 0.9) return true;
  }
  return false;
}

bool matchesFloor(const VoxelMap& map) {
  const std::optional<PlaneMatch> m = map.match(at({0.2, 0.2, 0.31}));
  return m && std::abs(m->plane.normal.z()) > 0.99;
}

}  // namespace

TEST_CASE("voxel map: a passer-by's trace is forgotten, the floor it stood on is not") {
  for (const uint32_t forget_after : {100u, 0u}) {
    DYNAMIC_SECTION("forget_after " << forget_after) {
      VoxelMapConfig config;
      config.forget_after = forget_after;
      VoxelMap map(config);
      std::mt19937 rng(21);
      for (int scan = 0; scan < 10; ++scan) map.insert(floorScan(rng));
      REQUIRE(map.voxelCount() == 1);
      const size_t nodes = map.nodeCount();
      // Two scans with the walker in view: its legs split the floor's voxel, its body makes a
      // voxel of its own.
      for (int scan = 0; scan < 2; ++scan) {
        std::vector<PointWithCov> points = floorScan(rng);
        append(points, walker(rng));
        map.insert(points);
      }
      CHECK(map.voxelCount() == 2);
      CHECK(map.nodeCount() > nodes + 1);
      CHECK(matchesWalker(map));
      CHECK(matchesFloor(map));
      // The walker gone, the floor seen on.
      for (int scan = 0; scan < 110; ++scan) map.insert(floorScan(rng));
      CHECK(matchesFloor(map));
      if (forget_after > 0) {
        CHECK_FALSE(matchesWalker(map));
        CHECK(map.voxelCount() == 1);
        // The split floor voxel keeps its floor octants only (4 of them, and the root).
        CHECK(map.nodeCount() <= 5);
      } else {
        CHECK(matchesWalker(map));
        CHECK(map.voxelCount() == 2);
      }
    }
  }
}

TEST_CASE("voxel map: a surface confirmed by enough scans stays when out of view") {
  VoxelMapConfig config;
  config.confirm_scans = 3;
  config.forget_after = 20;
  VoxelMap map(config);
  std::mt19937 rng(22);
  // A wall in voxel (2, 0, 0) in three scans, a patch in voxel (4, 0, 0) in two, then only the
  // floor for 100 scans.
  for (int scan = 0; scan < 3; ++scan) {
    std::vector<PointWithCov> points =
        rectangle(0, 2.4, {0.1, 0.1}, {0.9, 0.9}, 0.2, kSensor, rng);  // 25 points
    if (scan < 2) append(points, rectangle(0, 4.4, {0.1, 0.1}, {0.9, 0.9}, 0.2, kSensor, rng));
    map.insert(points);
  }
  REQUIRE(map.voxelCount() == 2);
  for (int scan = 0; scan < 100; ++scan) map.insert(floorScan(rng));
  CHECK(map.voxelCount() == 2);  // the floor's and the wall's
  const std::optional<PlaneMatch> wall = map.match(at({2.41, 0.5, 0.5}));
  REQUIRE(wall);
  CHECK(wall->plane.scans == 3);
  CHECK_FALSE(map.match(at({4.41, 0.5, 0.5})));
}

TEST_CASE("voxel map: confirm_scans below 1 is refused") {
  VoxelMapConfig config;
  config.confirm_scans = 0;
  CHECK_THROWS_WITH(VoxelMap(config), Catch::Contains("confirm_scans must be at least 1, got 0"));
}
