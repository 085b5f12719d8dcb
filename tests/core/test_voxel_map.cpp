#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"

using namespace stlio;

namespace {

constexpr double kRangeSigma = 0.01, kBearingSigma = 0.001;

// A measured point: its covariance from the range-bearing model as seen from `sensor` (no
// rotation between LiDAR and world here), its position drawn from that covariance.
PointWithCov measure(const Eigen::Vector3d& truth, const Eigen::Vector3d& sensor,
                     std::mt19937& rng) {
  std::normal_distribution<double> gauss;
  PointWithCov p;
  p.cov = rangeBearingCovariance(truth - sensor, kRangeSigma, kBearingSigma);
  const Eigen::Matrix3d l = p.cov.llt().matrixL();
  p.point = truth + l * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
  return p;
}

// Measured points on the axis-aligned rectangle {axis = at} x [lo, hi] in the two other axes.
std::vector<PointWithCov> rectangle(int axis, double at, const Eigen::Vector2d& lo,
                                    const Eigen::Vector2d& hi, double spacing,
                                    const Eigen::Vector3d& sensor, std::mt19937& rng) {
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  std::vector<PointWithCov> out;
  for (double u = lo(0); u <= hi(0) + 1e-9; u += spacing) {
    for (double v = lo(1); v <= hi(1) + 1e-9; v += spacing) {
      Eigen::Vector3d t;
      t(axis) = at;
      t(a) = u;
      t(b) = v;
      out.push_back(measure(t, sensor, rng));
    }
  }
  return out;
}

void append(std::vector<PointWithCov>& to, const std::vector<PointWithCov>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// A room: floor z = 0.3 and walls x = 0.4, y = 0.45, x = 7.6 (kept off voxel faces), scanned
// from the middle. Returned as four batches, like four scans.
const Eigen::Vector3d kSensor(4, 4, 1.5);
std::vector<std::vector<PointWithCov>> roomScans(uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<PointWithCov>> scans(4);
  for (int s = 0; s < 4; ++s) {
    const double shift = 0.025 * s;  // each scan samples the surfaces at different places
    std::vector<PointWithCov>& scan = scans[s];
    append(scan, rectangle(2, 0.3, {0.4 + shift, 0.45 + shift}, {7.6, 7.6}, 0.1, kSensor, rng));
    append(scan, rectangle(0, 0.4, {0.45 + shift, 0.3 + shift}, {7.6, 2.8}, 0.1, kSensor, rng));
    append(scan, rectangle(0, 7.6, {0.45 + shift, 0.3 + shift}, {7.6, 2.8}, 0.1, kSensor, rng));
    append(scan, rectangle(1, 0.45, {0.3 + shift, 0.4 + shift}, {2.8, 7.6}, 0.1, kSensor, rng));
  }
  return scans;
}

VoxelMap roomMap(VoxelMapConfig config = {}) {
  VoxelMap map(config);
  for (const auto& scan : roomScans(1)) map.insert(scan);
  return map;
}

PointWithCov query(const Eigen::Vector3d& p) {
  return {p, rangeBearingCovariance(p - kSensor, kRangeSigma, kBearingSigma)};
}

}  // namespace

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
  const Surface surfaces[] = {{2, 0.3, {1.13, 1.07}, {6.9, 6.9}},   // floor: x, y
                              {0, 0.4, {1.13, 1.07}, {6.9, 2.6}},   // wall: y, z
                              {0, 7.6, {1.13, 1.07}, {6.9, 2.6}},   // wall: y, z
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

TEST_CASE("voxel map: a corner voxel subdivides into planar children") {
  // A floor (z = 0.3) meeting a wall (x = 0.4) inside the single root voxel [0, 1)^3.
  std::mt19937 rng(9);
  const Eigen::Vector3d sensor(3, 0.5, 1.2);
  std::vector<PointWithCov> points =
      rectangle(2, 0.3, {0.42, 0.03}, {0.97, 0.97}, 0.025, sensor, rng);
  append(points, rectangle(0, 0.4, {0.03, 0.32}, {0.97, 0.97}, 0.025, sensor, rng));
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

TEST_CASE("voxel map: a point near a voxel face matches a plane of the neighbouring voxel") {
  // A wall at x = 0.97 in voxel (0, 0, 0); the queries lie in the empty voxel (1, 0, 0).
  std::mt19937 rng(4);
  std::vector<PointWithCov> wall;
  for (double y = 0.1; y < 0.9; y += 0.04) {
    for (double z = 0.1; z < 0.9; z += 0.04) {
      wall.push_back({Eigen::Vector3d(0.97, y, z) + Eigen::Vector3d(0.002, 0, 0) *
                                                        std::normal_distribution<double>()(rng),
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
  CHECK(a->plane.points == static_cast<int>(points.size()));
  CHECK(b->plane.points == a->plane.points);
  // The same points in the same order give the same sums, hence the same plane, bit for bit.
  CHECK(b->plane.cov == a->plane.cov);
  CHECK(b->distance == a->distance);
  // And the plane is the fit of all the points.
  const std::optional<Plane> fit = fitPlane(points, 0.01);
  REQUIRE(fit);
  CHECK((a->plane.center - fit->center).norm() < 1e-6);
  CHECK(std::abs(a->plane.normal.dot(fit->normal)) == Approx(1).margin(1e-9));
  CHECK((a->plane.cov - fit->cov).norm() < 1e-5 * fit->cov.norm());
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
