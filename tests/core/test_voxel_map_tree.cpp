// The voxel map's structure: octree splits, max_layer, demotion, freezing, refits, the LRU cap.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"
#include "test_voxel_map_scene.hpp"

using namespace stlio;
using namespace stlio::voxel_map_test;

TEST_CASE("voxel map: a corner voxel subdivides into planar children") {
  std::mt19937 rng(9);
  const std::vector<PointWithCov> points = cornerPoints(rng);
  REQUIRE_FALSE(fitPlane(points, 0.01));  // as a whole the voxel is not planar
  VoxelMap map(VoxelMapConfig{});
  map.insert(points);
  CHECK(map.voxelCount() == 1);
  CHECK(map.planeCount() >= 2);

  // Both faces match, each with its own normal.
  for (const double y : {0.2, 0.5, 0.8}) {
    const std::optional<PlaneMatch> wall = map.match(query(Eigen::Vector3d(0.41, y, 0.75)));
    REQUIRE(wall);
    CHECK(std::abs(wall->plane.normal.x()) > 0.99);
    CHECK(std::abs(wall->distance) == Approx(0.01).margin(0.005));
    const std::optional<PlaneMatch> floor = map.match(query(Eigen::Vector3d(0.75, y, 0.31)));
    REQUIRE(floor);
    CHECK(std::abs(floor->plane.normal.z()) > 0.99);
    CHECK(std::abs(floor->distance) == Approx(0.01).margin(0.005));
  }
}

TEST_CASE("voxel map: at max_layer a non-planar node stays without a plane") {
  std::mt19937 rng(9);
  const std::vector<PointWithCov> points = cornerPoints(rng);
  VoxelMapConfig config;
  config.max_layer = 0;  // the root cannot split
  VoxelMap map(config);
  map.insert(points);
  map.insert(points);  // more points: still refitted, still not planar
  CHECK(map.voxelCount() == 1);
  CHECK(map.planeCount() == 0);
  CHECK_FALSE(map.match(query(Eigen::Vector3d(0.41, 0.5, 0.75))));
  CHECK_FALSE(map.match(query(Eigen::Vector3d(0.75, 0.5, 0.31))));
}

TEST_CASE("voxel map: a plane that stops being planar splits") {
  std::mt19937 rng(10);
  const Eigen::Vector3d sensor(3, 0.5, 1.2);
  const auto floor = [&] {
    return rectangle(2, 0.3, {0.42, 0.03}, {0.97, 0.97}, 0.05, sensor, rng);
  };
  const auto wall = [&] {
    return rectangle(0, 0.4, {0.03, 0.32}, {0.97, 0.97}, 0.05, sensor, rng);
  };
  const PointWithCov on_floor = query(Eigen::Vector3d(0.75, 0.5, 0.31));
  const PointWithCov on_wall = query(Eigen::Vector3d(0.41, 0.5, 0.75));
  VoxelMap map(VoxelMapConfig{});
  map.insert(floor());  // the voxel sees only the floor: one plane
  CHECK(map.planeCount() == 1);
  REQUIRE(map.match(on_floor));
  CHECK(std::abs(map.match(on_floor)->plane.normal.z()) > 0.99);
  CHECK_FALSE(map.match(on_wall));
  map.insert(wall());  // then a wall: the floor plane no longer fits, the voxel splits
  const std::optional<PlaneMatch> w = map.match(on_wall);
  REQUIRE(w);
  CHECK(std::abs(w->plane.normal.x()) > 0.99);
  CHECK(map.planeCount() >= 1);
  map.insert(floor());  // the established floor's old points are gone: new ones rebuild it
  const std::optional<PlaneMatch> f = map.match(on_floor);
  REQUIRE(f);
  CHECK(std::abs(f->plane.normal.z()) > 0.99);
  REQUIRE(map.match(on_wall));
  CHECK(std::abs(map.match(on_wall)->plane.normal.x()) > 0.99);
  CHECK(map.planeCount() >= 2);
}

TEST_CASE("voxel map: a plane freezes at max_points_per_plane") {
  VoxelMapConfig config;
  config.max_points_per_plane = 30;
  VoxelMap map(config);
  std::mt19937 rng(2);
  const Eigen::Vector3d sensor(0.5, 0.5, 3);
  std::vector<PointWithCov> first = rectangle(2, 0.5, {0.1, 0.1}, {0.9, 0.9}, 0.16, sensor, rng);
  REQUIRE(first.size() == 36);
  first.resize(30);
  map.insert(first);
  const PointWithCov q = query(Eigen::Vector3d(0.5, 0.5, 0.5));
  const std::optional<PlaneMatch> before = map.match(q);
  REQUIRE(before);
  CHECK(before->plane.points == 30);
  // More points, on another height: ignored by the frozen plane.
  map.insert(rectangle(2, 0.52, {0.1, 0.1}, {0.9, 0.9}, 0.1, sensor, rng));
  const std::optional<PlaneMatch> after = map.match(q);
  REQUIRE(after);
  CHECK(after->plane.points == 30);
  CHECK(after->plane.center == before->plane.center);
  CHECK(after->distance == before->distance);
}

TEST_CASE("voxel map: planes refit as points arrive, in any batching") {
  std::mt19937 rng(8);
  const Eigen::Vector3d sensor(2, 2, 2);
  const std::vector<PointWithCov> points =
      rectangle(1, 2.6, {0.05, 2.05}, {0.95, 2.95}, 0.05, sensor, rng);  // voxel (2, 2, 0)
  VoxelMap one_batch(VoxelMapConfig{}), small_batches(VoxelMapConfig{});
  one_batch.insert(points);
  for (size_t i = 0; i < points.size(); i += 7) {
    small_batches.insert(std::vector<PointWithCov>(
        points.begin() + i, points.begin() + std::min(points.size(), i + 7)));
  }
  const PointWithCov q = query(Eigen::Vector3d(2.5, 2.61, 0.5));
  const std::optional<PlaneMatch> a = one_batch.match(q), b = small_batches.match(q);
  REQUIRE(a);
  REQUIRE(b);
  // One batch: refitted at its end with every point; it is the fit of all the points.
  const int n = static_cast<int>(points.size());
  CHECK(a->plane.points == n);
  const std::optional<Plane> fit = fitPlane(points, 0.01);
  REQUIRE(fit);
  CHECK((a->plane.center - fit->center).norm() < 1e-6);
  CHECK(std::abs(a->plane.normal.dot(fit->normal)) == Approx(1).margin(1e-9));
  CHECK((a->plane.cov - fit->cov).norm() < 1e-5 * fit->cov.norm());
  // Small batches: refitted whenever its point count grew by 1/16, so it lags by less than that.
  CHECK(b->plane.points <= n);
  CHECK(b->plane.points * 16 > n * 15);
  // The last points sit on one edge of the patch: the centre lags along the plane, not across.
  CHECK(std::abs(a->plane.normal.dot(b->plane.center - a->plane.center)) < 0.001);
  CHECK(std::abs(b->plane.normal.dot(a->plane.normal)) > std::cos(0.002));
  CHECK(b->distance == Approx(a->distance).margin(0.001));
}

TEST_CASE("voxel map: the voxel cap drops the least recently updated voxels") {
  VoxelMapConfig config;
  config.max_voxels = 3;
  std::mt19937 rng(6);
  // A horizontal patch in voxel (i, 0, 0).
  const auto patch = [&](int i) {
    return rectangle(2, 0.5, {i + 0.1, 0.1}, {i + 0.9, 0.9}, 0.1, Eigen::Vector3d(i + 0.5, 0.5, 2),
                     rng);
  };
  const auto present = [](const VoxelMap& map, int i) {
    return map.match(query(Eigen::Vector3d(i + 0.5, 0.5, 0.505))).has_value();
  };
  VoxelMap map(config);
  map.insert(patch(0));
  map.insert(patch(1));
  map.insert(patch(2));
  CHECK(map.voxelCount() == 3);
  map.insert(patch(0));  // voxel 0 is updated again: voxel 1 is now the oldest
  map.insert(patch(3));
  CHECK(map.voxelCount() == 3);
  CHECK(map.planeCount() == 3);
  CHECK(present(map, 0));
  CHECK_FALSE(present(map, 1));
  CHECK(present(map, 2));
  CHECK(present(map, 3));

  // Within one batch too: the voxels updated last survive.
  std::vector<PointWithCov> all;
  for (int i = 10; i < 16; ++i) append(all, patch(i));
  map.insert(all);
  CHECK(map.voxelCount() == 3);
  for (int i = 10; i < 16; ++i) CHECK(present(map, i) == (i >= 13));

  // A large map under a cap.
  config.max_voxels = 40;
  const VoxelMap room = roomMap(config);
  CHECK(room.voxelCount() == 40);
  CHECK(room.planeCount() >= 40);
}

TEST_CASE("voxel map: memoryBytes grows with the voxels and is bounded by the cap") {
  VoxelMapConfig config;
  std::mt19937 rng(8);
  const auto patch = [&](int i) {
    return rectangle(2, 0.5, {i + 0.1, 0.1}, {i + 0.9, 0.9}, 0.1, Eigen::Vector3d(i + 0.5, 0.5, 2),
                     rng);
  };
  VoxelMap map(config);
  const size_t empty = map.memoryBytes();
  map.insert(patch(0));
  const size_t one = map.memoryBytes();
  // A voxel holds at least its root node and the points it keeps for a split.
  CHECK(one > empty + sizeof(Eigen::Vector3f) * 10);
  for (int i = 1; i < 20; ++i) map.insert(patch(i));
  const size_t twenty = map.memoryBytes();
  CHECK(twenty > one + 10 * (one - empty));

  // Under a cap of 5 voxels, 20 patches hold about what 5 do (the slots of evicted voxels are
  // reused, their octrees freed).
  config.max_voxels = 5;
  VoxelMap capped(config), five(config);
  for (int i = 0; i < 5; ++i) five.insert(patch(i));
  for (int i = 0; i < 20; ++i) capped.insert(patch(i));
  CHECK(capped.voxelCount() == 5);
  CHECK(capped.memoryBytes() < 1.5 * five.memoryBytes());
}

TEST_CASE(
    "voxel map: an established plane keeps no more room for points than its next refit needs") {
  // One voxel, one plane established by a first scan of 64 points, then fed 3 points a scan: it
  // keeps only the points since its last refit (a few, at about 100 points), so its memory is
  // that of its node and plane plus a little, not the room the first 64 points took (2.5 KB).
  std::mt19937 rng(9);
  VoxelMap map(VoxelMapConfig{});
  const Eigen::Vector3d sensor(0.5, 0.5, 3);
  map.insert(rectangle(2, 0.5, {0.05, 0.05}, {0.95, 0.95}, 0.12, sensor, rng));  // 64 points
  REQUIRE(map.planeCount() == 1);
  size_t most = 0;
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int scan = 0; scan < 20; ++scan) {
    std::vector<PointWithCov> few;
    for (int i = 0; i < 3; ++i) few.push_back(measure({u(rng), u(rng), 0.5}, sensor, rng));
    map.insert(few);
    most = std::max(most, map.memoryBytes());
  }
  CHECK(map.planeCount() == 1);
  // The node (1 KB), its match plane (0.5 KB), the hash buckets and scratch: about 3 KB.
  INFO("most " << most << " B");
  CHECK(most < 3500);
}

TEST_CASE("voxel map: an octant's first few points wait in its split parent, then make its node") {
  // The corner voxel of the first test splits; its octant [0.5, 1)^3 stays empty.
  std::mt19937 rng(9);
  VoxelMap map(VoxelMapConfig{});
  map.insert(cornerPoints(rng));
  const size_t planes = map.planeCount();
  const size_t nodes = map.nodeCount();
  // A patch at z = 0.8 in the empty octant, a few points at a time.
  const std::vector<PointWithCov> patch =
      rectangle(2, 0.8, {0.6, 0.6}, {0.95, 0.95}, 0.05, cornerSensor(), rng);  // 64 points
  REQUIRE(patch.size() >= 40);
  map.insert({patch.begin(), patch.begin() + 4});  // fewer than min_points_to_fit (5)
  // Four stored points (40 B each), not a 1 KB node.
  CHECK(map.nodeCount() == nodes);
  CHECK(map.planeCount() == planes);
  CHECK_FALSE(map.match(query(Eigen::Vector3d(0.75, 0.75, 0.81))));
  map.insert({patch.begin() + 4, patch.end()});
  CHECK(map.nodeCount() == nodes + 1);
  CHECK(map.planeCount() == planes + 1);
  const std::optional<PlaneMatch> m = map.match(query(Eigen::Vector3d(0.75, 0.75, 0.81)));
  REQUIRE(m);
  CHECK(std::abs(m->plane.normal.z()) > 0.99);
  CHECK(m->plane.points == static_cast<int>(patch.size()));  // the waiting points included
  CHECK(m->plane.scans == 2);
}
