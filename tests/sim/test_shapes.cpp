#include <catch2/catch.hpp>

#include "stlio/sim/shapes.hpp"

using namespace stlio::sim;

TEST_CASE("ray meets a turned box on its near face") {
  Box box;
  box.center = {10, 0, 1};
  box.half_size = {1, 2, 1};
  box.yaw = M_PI / 2;  // long side now along x
  const auto hit = box.intersect({{0, 0, 1}, {1, 0, 0}});
  REQUIRE(hit);
  CHECK(hit->range == Approx(8.0));  // half length 2 along x after the turn
  CHECK(hit->normal.x() == Approx(-1.0));
  CHECK_FALSE(box.intersect({{0, 0, 1}, {-1, 0, 0}}));
  CHECK(box.distance({10, 0, 3}) == Approx(1.0));
  CHECK(box.distance({10, 0, 1}) == Approx(1.0));  // centre: 1 m from top and bottom faces
}

TEST_CASE("ray meets a cylinder side and cap") {
  Cylinder c;
  c.center = {5, 0};
  c.radius = 1;
  c.z_min = 0;
  c.z_max = 2;
  const auto side = c.intersect({{0, 0, 1}, {1, 0, 0}});
  REQUIRE(side);
  CHECK(side->range == Approx(4.0));
  const Eigen::Vector3d down = Eigen::Vector3d(0, 0, -1);
  const auto cap = c.intersect({{5, 0, 10}, down});
  REQUIRE(cap);
  CHECK(cap->range == Approx(8.0));
  CHECK(cap->normal.z() == Approx(1.0));
  CHECK(c.distance({5, 3, 1}) == Approx(2.0));
}

TEST_CASE("ground plane and bounding box slab test") {
  GroundPlane g;
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 0, -1).normalized();
  const auto hit = g.intersect({{0, 0, 2}, dir});
  REQUIRE(hit);
  CHECK(hit->range == Approx(2 * std::sqrt(2.0)));
  Aabb box{{1, -1, -1}, {2, 1, 1}};
  const Ray ray{{0, 0, 0}, {1, 0, 0}};
  CHECK(box.hit(ray, ray.direction.cwiseInverse(), 10));
  CHECK_FALSE(box.hit(ray, ray.direction.cwiseInverse(), 0.5));
}
