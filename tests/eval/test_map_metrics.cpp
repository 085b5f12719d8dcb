// Static-map SA / DA / HA with the 0.05 m nearest-neighbour rule, on the hash grid.
#include <catch2/catch.hpp>
#include <random>

#include "stlio/eval/map_metrics.hpp"
#include "stlio/eval/point_hash_grid.hpp"

TEST_CASE("output points at 0.04 m keep, at 0.06 m do not") {
  // Two static and two dynamic GT points; the map has a point 0.04 m from static 0 and from
  // dynamic 0 (both kept), 0.06 m from static 1 and dynamic 1 (both removed).
  const std::vector<Eigen::Vector3f> gt = {{0, 0, 0}, {5, 0, 0}, {0, 5, 0}, {0, 0, 5}};
  const std::vector<bool> dynamic = {false, false, true, true};
  const std::vector<Eigen::Vector3f> map = {
      {0.04f, 0, 0}, {5, 0.06f, 0}, {0, 5, 0.04f}, {0, -0.06f, 5}};
  const auto m = stlio::eval::evaluateMap(gt, dynamic, map, 0.05);
  CHECK(m.gt_static == 2);
  CHECK(m.gt_dynamic == 2);
  CHECK(m.static_kept == 1);
  CHECK(m.dynamic_removed == 1);
  CHECK(m.sa == Approx(0.5));
  CHECK(m.da == Approx(0.5));
  CHECK(m.ha == Approx(0.5));
  // With a 0.07 m radius everything is kept.
  const auto wide = stlio::eval::evaluateMap(gt, dynamic, map, 0.07);
  CHECK(wide.static_kept == 2);
  CHECK(wide.dynamic_removed == 0);
  CHECK(wide.da == Approx(0.0));
  CHECK(wide.ha == Approx(0.0));
}

TEST_CASE("the hash grid agrees with brute force, across cell borders and negative coordinates") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<Eigen::Vector3f> points(400);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  const double r = 0.05;
  const stlio::eval::PointHashGrid grid(points, r);
  int hits = 0;
  for (int q = 0; q < 2000; ++q) {
    const Eigen::Vector3f query(u(rng), u(rng), u(rng));
    bool brute = false;
    for (const auto& p : points) {
      brute = brute || (p.cast<double>() - query.cast<double>()).squaredNorm() <= r * r;
    }
    hits += brute ? 1 : 0;
    REQUIRE(grid.hasPointWithin(query) == brute);
  }
  CHECK(hits > 100);  // both outcomes exercised
  CHECK(hits < 1900);
}
