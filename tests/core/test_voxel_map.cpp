// The voxel map's matches: right plane, sensible sigma, gates, neighbour voxels, likelihood,
// determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"
#include "test_voxel_map_scene.hpp"

using namespace stlio;
using namespace stlio::voxel_map_test;

TEST_CASE("voxel map: points on the room's surfaces match their plane") {
  const VoxelMap map = roomMap();
  CHECK(map.voxelCount() > 50);
  CHECK(map.planeCount() >= map.voxelCount());  // every voxel holds surface; corners split

  // Query rectangles on each surface, in its two in-plane axes (axis + 1, axis + 2) % 3, kept
  // off the corners.
  struct Surface {
    int axis;
    double at;
    Eigen::Vector2d lo, hi;
  };
  const Surface surfaces[] = {{2, 0.3, {1.13, 1.07}, {6.9, 6.9}},    // floor: x, y
                              {0, 0.4, {1.13, 1.07}, {6.9, 2.6}},    // wall: y, z
                              {0, 7.6, {1.13, 1.07}, {6.9, 2.6}},    // wall: y, z
                              {1, 0.45, {1.07, 1.13}, {2.6, 6.9}}};  // wall: z, x
  // Offsets off the surface, inside the 3-sigma gate of a ~1 cm residual sigma.
  const double offset = 0.012;
  for (const Surface& s : surfaces) {
    int matched = 0, total = 0;
    for (double u = s.lo(0); u < s.hi(0); u += 0.37) {
      for (double v = s.lo(1); v < s.hi(1); v += 0.29) {
        Eigen::Vector3d p;
        p(s.axis) = s.at + (s.at > 4 ? -offset : offset);  // toward the room's inside
        p((s.axis + 1) % 3) = u;
        p((s.axis + 2) % 3) = v;
        ++total;
        const std::optional<PlaneMatch> m = map.match(query(p));
        if (!m) continue;
        ++matched;
        INFO("surface axis " << s.axis << " at " << s.at << ", query " << p.transpose());
        CHECK(std::abs(m->plane.normal(s.axis)) > 0.995);
        CHECK(std::abs(m->distance) == Approx(offset).margin(0.006));
        // The residual sigma is dominated by the point's own ~1 cm range noise.
        CHECK(m->sigma > 0.003);
        CHECK(m->sigma < 0.03);
        CHECK(std::abs(m->distance) < map.config().sigma_gate * m->sigma);
        CHECK(m->distance == Approx(m->plane.normal.dot(p - m->plane.center)).margin(1e-12));
      }
    }
    INFO("surface axis " << s.axis << ": " << matched << " of " << total << " matched");
    CHECK(matched >= 0.95 * total);
  }
}

TEST_CASE("voxel map: points away from every plane do not match") {
  const VoxelMap map = roomMap();
  for (const Eigen::Vector3d& p : {
           Eigen::Vector3d(4.5, 4.5, 0.5),   // 20 cm above the floor, in a floor voxel
           Eigen::Vector3d(4.2, 3.7, 0.85),  // 55 cm above it
           Eigen::Vector3d(4.5, 4.5, 1.5),   // empty voxel in the middle of the room
           Eigen::Vector3d(1.5, 4.5, 1.5),   // 1.1 m from the wall, voxel next to it is empty
           Eigen::Vector3d(30, -20, 0.3),    // outside the mapped area, at floor height
       }) {
    INFO("query " << p.transpose());
    CHECK_FALSE(map.match(query(p)));
  }
  // Non-finite queries are refused, not undefined behaviour.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(map.match(query(Eigen::Vector3d(nan, 1, 1))));
  CHECK_FALSE(map.match({Eigen::Vector3d(2, 2, 0.3), Eigen::Matrix3d::Constant(nan)}));
  CHECK_FALSE(map.match(query(Eigen::Vector3d(1e300, 0, 0))));
}

TEST_CASE("voxel map: a point near a voxel face matches a plane of the neighbouring voxel") {
  // A wall at x = 0.97 in voxel (0, 0, 0); the queries lie in the empty voxel (1, 0, 0).
  std::mt19937 rng(4);
  std::vector<PointWithCov> wall;
  for (double y = 0.1; y < 0.9; y += 0.04) {
    for (double z = 0.1; z < 0.9; z += 0.04) {
      wall.push_back({Eigen::Vector3d(0.97, y, z) +
                          Eigen::Vector3d(0.002, 0, 0) * std::normal_distribution<double>()(rng),
                      4e-6 * Eigen::Matrix3d::Identity()});
    }
  }
  VoxelMap map(VoxelMapConfig{});
  map.insert(wall);
  REQUIRE(map.voxelCount() == 1);
  const Eigen::Matrix3d small = 4e-4 * Eigen::Matrix3d::Identity();  // 2 cm
  const std::optional<PlaneMatch> m = map.match({Eigen::Vector3d(1.01, 0.5, 0.5), small});
  REQUIRE(m);
  CHECK(std::abs(m->distance) == Approx(0.04).margin(0.003));
  CHECK(m->sigma == Approx(0.02).epsilon(0.05));
  // With a 20 cm point sigma the gate would accept x = 1.3 too, but that point is in the middle
  // of its voxel: the neighbour is only consulted within a quarter voxel of the face.
  const Eigen::Matrix3d big = 0.04 * Eigen::Matrix3d::Identity();
  CHECK(map.match({Eigen::Vector3d(1.2, 0.5, 0.5), big}));
  CHECK_FALSE(map.match({Eigen::Vector3d(1.3, 0.5, 0.5), big}));
}

TEST_CASE("voxel map: of several accepted planes the most likely one is returned") {
  // Two horizontal patches, z = 0.9 in voxel (0, 0, 0) and z = 1.1 in voxel (0, 0, 1); queries
  // between them, near the shared face, with a 10 cm sigma that both gates accept.
  std::mt19937 rng(13);
  const Eigen::Vector3d sensor(0.5, 0.5, 3);
  const std::vector<PointWithCov> low =
      rectangle(2, 0.9, {0.1, 0.1}, {0.9, 0.9}, 0.05, sensor, rng);
  const std::vector<PointWithCov> high =
      rectangle(2, 1.1, {0.1, 0.1}, {0.9, 0.9}, 0.05, sensor, rng);
  VoxelMap only_low(VoxelMapConfig{}), only_high(VoxelMapConfig{}), both(VoxelMapConfig{});
  only_low.insert(low);
  only_high.insert(high);
  both.insert(low);
  both.insert(high);
  const auto likelihood = [](const PlaneMatch& m) {
    return std::exp(-0.5 * m.distance * m.distance / (m.sigma * m.sigma)) / m.sigma;
  };
  int from_low = 0, from_high = 0;
  for (const double z : {0.93, 0.96, 0.98, 0.995, 1.005, 1.02, 1.04, 1.07}) {
    const PointWithCov q{Eigen::Vector3d(0.5, 0.5, z), 0.01 * Eigen::Matrix3d::Identity()};
    const std::optional<PlaneMatch> a = only_low.match(q), b = only_high.match(q),
                                    c = both.match(q);
    INFO("z " << z);
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(c);
    const bool low_wins = likelihood(*a) > likelihood(*b);
    const PlaneMatch& expected = low_wins ? *a : *b;
    (low_wins ? from_low : from_high)++;
    CHECK(c->distance == expected.distance);
    CHECK(c->sigma == expected.sigma);
    CHECK(c->plane.center == expected.plane.center);
  }
  // Each side won somewhere: the choice is not just "own voxel first".
  CHECK(from_low > 0);
  CHECK(from_high > 0);
}

TEST_CASE("voxel map: identical input gives identical matches, bit for bit") {
  VoxelMapConfig config;
  config.max_voxels = 60;  // eviction takes part too
  const VoxelMap a = roomMap(config), b = roomMap(config);
  REQUIRE(a.voxelCount() == b.voxelCount());
  REQUIRE(a.planeCount() == b.planeCount());
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> x(0, 8), z(0, 3);
  int matched = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(x(rng), x(rng), i % 2 ? 0.3 + 0.01 * z(rng) : z(rng));
    const std::optional<PlaneMatch> ma = a.match(query(p)), mb = b.match(query(p));
    REQUIRE(ma.has_value() == mb.has_value());
    if (!ma) continue;
    ++matched;
    REQUIRE(ma->distance == mb->distance);
    REQUIRE(ma->sigma == mb->sigma);
    REQUIRE(ma->plane.normal == mb->plane.normal);
    REQUIRE(ma->plane.center == mb->plane.center);
    REQUIRE(ma->plane.cov == mb->plane.cov);
  }
  CHECK(matched > 100);
}

TEST_CASE("voxel map: non-finite input points are ignored") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  VoxelMap map(VoxelMapConfig{});
  map.insert({{Eigen::Vector3d(nan, 0, 0), Eigen::Matrix3d::Identity()},
              {Eigen::Vector3d(inf, 0, 0), Eigen::Matrix3d::Identity()},
              {Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Constant(nan)},
              {Eigen::Vector3d(1e30, 0, 0), Eigen::Matrix3d::Identity()}});
  CHECK(map.voxelCount() == 0);
  CHECK(map.planeCount() == 0);
  CHECK_THROWS_AS(VoxelMap(VoxelMapConfig{0.0}), std::invalid_argument);
}
