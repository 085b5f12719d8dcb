// The map-building stage's test against M_v: unstable points on ground held over several scans
// return to STATIC; anything else keeps its stability. Also the planes' scan count it reads.
#include <catch2/catch.hpp>

#include <vector>

#include "stlio/core/long_term_surface.hpp"
#include "stlio/core/voxel_map.hpp"

using namespace stlio;

namespace {

const Eigen::Matrix3d kCov = Eigen::Matrix3d::Identity() * 1e-4;  // 1 cm

// One scan's worth of points on the plane z = height (horizontal) or x = height (a wall),
// spread over [0, 4) m, with a sub-millimetre scatter so the fit is well-posed.
std::vector<PointWithCov> surfaceScan(double height, bool wall, int scan) {
  std::vector<PointWithCov> out;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      const double u = 0.1 * i + 0.013 * scan, v = 0.1 * j + 0.007 * scan;
      const double off = 1e-4 * (((i * 7 + j * 3 + scan) % 5) - 2);
      PointWithCov p;
      p.point = wall ? Eigen::Vector3d(height + off, u, v) : Eigen::Vector3d(u, v, height + off);
      p.cov = kCov;
      out.push_back(p);
    }
  }
  return out;
}

VoxelMap mapOf(double height, bool wall, int scans) {
  VoxelMap map(VoxelMapConfig{});
  for (int s = 0; s < scans; ++s) map.insert(surfaceScan(height, wall, s));
  return map;
}

// The sensor at (2, 2, sensor_z), axes aligned with the world's.
Eigen::Isometry3d sensorAt(double sensor_z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(2, 2, sensor_z);
  return T;
}

RegistrationPoint bodyPoint(const Eigen::Isometry3d& world_T_body, const Eigen::Vector3d& world) {
  RegistrationPoint p;
  p.body = world_T_body.inverse() * world;
  p.body_cov = kCov;
  return p;
}

}  // namespace

TEST_CASE("voxel map: a plane counts the scans that gave it points") {
  for (int scans : {1, 2, 5}) {
    const VoxelMap map = mapOf(0.05, false, scans);
    PointWithCov q;
    q.point = Eigen::Vector3d(1.55, 1.45, 0.05);
    q.cov = kCov;
    const std::optional<PlaneMatch> m = map.match(q);
    REQUIRE(m);
    CHECK(m->plane.scans == scans);
  }
}

TEST_CASE("voxel map: a plane that splits keeps counting its scans in the child") {
  // Few points per scan, so the young plane keeps its history and pushes it down when a wall
  // enters its voxel: the floor child has then seen the two earlier scans, and counts on.
  VoxelMap map(VoxelMapConfig{});
  const auto floorScan = [](int scan) {
    std::vector<PointWithCov> out;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        out.push_back({Eigen::Vector3d(0.1 + 0.1 * i + 0.01 * scan, 0.1 + 0.1 * j, 0.05), kCov});
    return out;
  };
  map.insert(floorScan(0));
  map.insert(floorScan(1));
  std::vector<PointWithCov> wall;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      wall.push_back({Eigen::Vector3d(0.9, 0.55 + 0.1 * i, 0.55 + 0.1 * j), kCov});
  map.insert(wall);
  PointWithCov q;
  q.point = Eigen::Vector3d(0.2, 0.2, 0.05);
  q.cov = kCov;
  std::optional<PlaneMatch> m = map.match(q);
  REQUIRE(m);
  CHECK(std::abs(m->plane.normal.z()) > 0.99);
  CHECK(m->plane.scans == 2);
  map.insert(floorScan(3));
  m = map.match(q);
  REQUIRE(m);
  CHECK(m->plane.scans == 3);
}

TEST_CASE("long-term surfaces: unstable points on held ground become stable, nothing else") {
  const Eigen::Isometry3d sensor = sensorAt(1.9);
  const std::vector<RegistrationPoint> points = {
      bodyPoint(sensor, {1.55, 1.45, 0.06}),  // on the ground (1 cm off): returned
      bodyPoint(sensor, {1.55, 1.45, 0.55}),  // half a metre above it: a moving object
      bodyPoint(sensor, {2.55, 2.45, 0.05}),  // on the ground but judged stable already
      bodyPoint(sensor, {2.15, 1.25, 0.05}),  // on the ground, unreliable: not touched
  };
  const LongTermSurfaceConfig config;
  std::vector<Stability> st = {Stability::kUnstable, Stability::kUnstable, Stability::kStable,
                               Stability::kUnreliable};

  SECTION("ground held over several scans") {
    const VoxelMap map = mapOf(0.05, false, 3);
    CHECK(returnLongTermSurfaces(map, sensor, points, config, st) == 1);
    CHECK(st == std::vector<Stability>{Stability::kStable, Stability::kUnstable, Stability::kStable,
                                       Stability::kUnreliable});
  }
  SECTION("the residual gate: 2.5 sigmas off is out at max_sigma 2, in at 2.9") {
    const VoxelMap map = mapOf(0.05, false, 3);
    PointWithCov on;
    on.point = Eigen::Vector3d(1.55, 1.45, 0.05);
    on.cov = kCov;
    const std::optional<PlaneMatch> m = map.match(on);
    REQUIRE(m);
    // The residual's sigma grows off the plane: step out until the point is 2.5 sigmas off.
    Eigen::Vector3d off = on.point;
    for (double d = 0; d < 0.1; d += 0.0005) {
      PointWithCov q = on;
      q.point = on.point + d * m->plane.normal;
      const std::optional<PlaneMatch> mq = map.match(q);
      if (mq && std::abs(mq->distance) >= 2.5 * mq->sigma) {
        off = q.point;
        break;
      }
    }
    REQUIRE(off != on.point);
    std::vector<RegistrationPoint> one = {bodyPoint(sensor, off)};
    std::vector<Stability> s = {Stability::kUnstable};
    CHECK(returnLongTermSurfaces(map, sensor, one, config, s) == 0);
    LongTermSurfaceConfig wider;
    wider.max_sigma = 2.9;  // below the map's own match gate (3)
    CHECK(returnLongTermSurfaces(map, sensor, one, wider, s) == 1);
  }
  SECTION("a plane of one scan is the trace of one passage, not held ground") {
    const VoxelMap map = mapOf(0.05, false, 1);
    CHECK(returnLongTermSurfaces(map, sensor, points, config, st) == 0);
    CHECK(st[0] == Stability::kUnstable);
  }
  SECTION("the test off") {
    const VoxelMap map = mapOf(0.05, false, 3);
    LongTermSurfaceConfig off;
    off.min_scans = 0;
    CHECK(returnLongTermSurfaces(map, sensor, points, off, st) == 0);
    CHECK(st[0] == Stability::kUnstable);
  }
  SECTION("a horizontal plane near the sensor's height (a head, a roof) is not ground") {
    const VoxelMap map = mapOf(1.5, false, 5);
    const Eigen::Isometry3d low = sensorAt(1.9);
    std::vector<RegistrationPoint> roof = {bodyPoint(low, {1.55, 1.45, 1.51})};
    std::vector<Stability> one = {Stability::kUnstable};
    CHECK(returnLongTermSurfaces(map, low, roof, config, one) == 0);
    CHECK(one[0] == Stability::kUnstable);
    // The same plane is ground to a sensor high above it.
    const Eigen::Isometry3d high = sensorAt(3.0);
    roof = {bodyPoint(high, {1.55, 1.45, 1.51})};
    CHECK(returnLongTermSurfaces(map, high, roof, config, one) == 1);
    CHECK(one[0] == Stability::kStable);
  }
  SECTION("a wall is not ground, however long it was held (a walker's flank leaves walls)") {
    const VoxelMap map = mapOf(1.3, true, 5);
    std::vector<RegistrationPoint> on_wall = {bodyPoint(sensorAt(3.5), {1.31, 1.45, 1.55})};
    std::vector<Stability> one = {Stability::kUnstable};
    CHECK(returnLongTermSurfaces(map, sensorAt(3.5), on_wall, config, one) == 0);
    LongTermSurfaceConfig any_tilt;
    any_tilt.max_tilt = 1.5707963267948966;  // 90 deg: any plane, an exactly vertical one too
    CHECK(returnLongTermSurfaces(map, sensorAt(3.5), on_wall, any_tilt, one) == 1);
  }
  SECTION("sizes must agree") {
    const VoxelMap map = mapOf(0.05, false, 3);
    std::vector<Stability> short_st = {Stability::kUnstable};
    CHECK_THROWS_AS(returnLongTermSurfaces(map, sensor, points, config, short_st),
                    std::invalid_argument);
  }
}
