#include <catch2/catch.hpp>

#include "stlio/core/filter_state.hpp"
#include "stlio/core/voxel_downsample.hpp"

using namespace stlio;

TEST_CASE("state [+] and [-] are inverse") {
  FilterState a;
  a.rotation = expSo3(Eigen::Vector3d(0.3, -0.2, 1.0));
  a.position = Eigen::Vector3d(1, 2, 3);
  Vector18d d;
  for (int i = 0; i < 18; ++i) d[i] = 0.01 * (i + 1) * (i % 2 ? -1 : 1);
  const FilterState b = a.plus(d);
  CHECK((b.minus(a) - d).norm() < 1e-12);
  CHECK(a.minus(a).norm() == 0);
  CHECK((logSo3(expSo3(Eigen::Vector3d(0.1, 0.2, -0.3))) - Eigen::Vector3d(0.1, 0.2, -0.3)).norm() <
        1e-12);
}

TEST_CASE("voxel downsampling keeps one real point per voxel and maps every input to it") {
  std::vector<Eigen::Vector3d> pts = {
      {0.10, 0.10, 0.10},  // voxel (0,0,0), far from its centre (0.25)
      {0.24, 0.26, 0.25},  // voxel (0,0,0), nearest the centre: kept
      {0.60, 0.10, 0.10},  // voxel (1,0,0)
      {-0.1, 0.10, 0.10},  // voxel (-1,0,0)
      {0.20, 0.20, 0.20},  // voxel (0,0,0)
      {5.00, 5.00, 5.00},  // masked out
  };
  const std::vector<uint8_t> mask = {1, 1, 1, 1, 1, 0};
  const Downsampled d = voxelDownsample(pts, 0.5, &mask);
  REQUIRE(d.kept.size() == 3);
  CHECK(d.kept[0] == 1);
  CHECK(d.kept[1] == 2);
  CHECK(d.kept[2] == 3);
  CHECK(d.represented_by == std::vector<int32_t>{0, 0, 1, 2, 0, -1});
}
