// Map metrics read from PCD files written with stlio_io.
#include <catch2/catch.hpp>

#include "eval_test_files.hpp"
#include "stlio/eval/map_files.hpp"
#include "stlio/io/pcd.hpp"

TEST_CASE("map PCD pair: 0.04 m counts as kept, 0.06 m as removed") {
  const auto dir = stlio::eval::test::freshDir("map_files");
  const std::string gt = (dir / "gt_cloud.pcd").string();
  const std::string map = (dir / "static_map.pcd").string();
  // Static: 3 points, 2 with a map point at 0.04 m, 1 with the nearest at 0.06 m -> SA = 2/3.
  // Dynamic: 2 points, 1 with a map point at 0.04 m (kept), 1 at 0.06 m (removed) -> DA = 1/2.
  stlio::io::writePcd(gt,
                      {{0, 0, 0, 0}, {10, 0, 0, 0}, {20, 0, 0, 0}, {0, 10, 0, 1}, {0, 20, 0, 1}});
  stlio::io::writePcd(map, {{0.04f, 0, 0, 0},
                            {10, -0.04f, 0, 0},
                            {20, 0, 0.06f, 0},
                            {0, 10, -0.04f, 0},
                            {-0.06f, 20, 0, 0},
                            {50, 50, 50, 0}});
  const auto m = stlio::eval::evaluateMapFiles(map, gt, 0.05);
  CHECK(m.gt_points == 5);
  CHECK(m.output_points == 6);
  CHECK(m.gt_static == 3);
  CHECK(m.static_kept == 2);
  CHECK(m.gt_dynamic == 2);
  CHECK(m.dynamic_removed == 1);
  CHECK(m.sa == Approx(2.0 / 3.0));
  CHECK(m.da == Approx(0.5));
  CHECK(m.ha == Approx(2.0 * (2.0 / 3.0) * 0.5 / (2.0 / 3.0 + 0.5)));
}

TEST_CASE("a ground-truth intensity other than 0 or 1 is refused") {
  const auto dir = stlio::eval::test::freshDir("map_files_bad");
  const std::string gt = (dir / "gt_cloud.pcd").string();
  stlio::io::writePcd(gt, {{0, 0, 0, 0}, {1, 0, 0, 0.5f}});
  CHECK_THROWS_WITH(stlio::eval::evaluateMapFiles(gt, gt, 0.05),
                    Catch::Contains("point 1: intensity 0.5"));
}
