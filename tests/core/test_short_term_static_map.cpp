// The short-term static map M_scc.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

#include "stlio/core/short_term_static_map.hpp"

#include "static_mapping_test_helpers.hpp"

using namespace stlio;
using namespace stlio::static_mapping_test;
using Eigen::Vector3d;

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

TEST_CASE(
    "short-term static map: points needing a voxel beyond max_voxels are refused and counted") {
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
  for (int i = 0; i < 4; ++i) CHECK_FALSE(m.isStatic(five[i]));  // expired, their slots reused
  m.update(10.1, kSensor, {five[0], five[0]});                   // a reused slot starts from zero
  CHECK(m.voxelCount() == 2);
  CHECK(m.isStatic(five[0]));
  m.update(12.05, kSensor, {});  // the scan at 10.0 expires, the one at 10.1 not yet
  CHECK(m.voxelCount() == 1);
  CHECK_FALSE(m.isStatic(five[4]));
  CHECK(m.isStatic(five[0]));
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
  // Slots are 32-bit: the cap must leave the "none" value free.
  CHECK_THROWS_AS(make([](auto& c) { c.max_voxels = size_t{UINT32_MAX}; }), std::invalid_argument);
  CHECK_NOTHROW(make([](auto& c) { c.max_voxels = size_t{UINT32_MAX} - 1; }));
  CHECK_THROWS_AS(make([](auto& c) { c.min_scans = 0; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) { c.min_scans = 65; }), std::invalid_argument);
  CHECK_NOTHROW(make([](auto& c) { c.min_scans = 64; }));
  CHECK_THROWS_AS(make([](auto& c) { c.max_voxels = 0; }), std::invalid_argument);
  // A scan lists its voxels as 16-bit offsets from the sensor's voxel.
  CHECK_NOTHROW(make([](auto& c) { c.max_range = 0.2 * 32765; }));
  CHECK_THROWS_AS(make([](auto& c) { c.max_range = 0.2 * 32770; }), std::invalid_argument);
  CHECK_THROWS_AS(make([](auto& c) {
                    c.voxel_size = 0.05;
                    c.max_range = 2000;
                  }),
                  std::invalid_argument);
}

TEST_CASE("short-term static map: a voxel's points add up past a scan entry's 65535, far away") {
  // 70000 points in one voxel of one scan, the sensor 5 km from the origin (offsets from its
  // voxel): all of them count, and they expire together.
  const Vector3d sensor(5000.0, -3000.0, 2.0);
  const std::vector<Vector3d> many(70000, sensor + Vector3d(10.05, 0.05, 0.05));
  ShortTermStaticMap m(ShortTermStaticMapConfig{0.2, 2.0, 70000, 1, 40.0, 1000});
  m.update(0.0, sensor, many);
  CHECK(m.voxelCount() == 1);
  CHECK(m.isStatic(many[0]));
  ShortTermStaticMap fewer(ShortTermStaticMapConfig{0.2, 2.0, 70001, 1, 40.0, 1000});
  fewer.update(0.0, sensor, many);
  CHECK_FALSE(fewer.isStatic(many[0]));
  // Points on both sides of the sensor, at the edge of the range.
  m.update(0.1, sensor, {sensor + Vector3d(-39.9, 0, 0), sensor + Vector3d(0, 39.9, -0.05)});
  CHECK(m.voxelCount() == 3);
  m.update(3.0, sensor, {});
  CHECK(m.voxelCount() == 0);
  CHECK_FALSE(m.isStatic(many[0]));
}
