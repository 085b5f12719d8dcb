#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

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

TEST_CASE(
    "voxel downsampling of a large cloud (two parts at once) equals one pass in input order") {
  // A reference pass, written plainly: the nearest point to each voxel's centre (ties: the
  // earlier), voxels numbered in first-seen order.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 30000; ++i) {
    if (i % 97 == 0) {
      pts.emplace_back(std::nan(""), 0, 0);
    } else if (i % 5 == 0 && i > 20000) {
      pts.push_back(pts[static_cast<size_t>(i) - 15000]);  // a tie across the two parts
    } else {
      pts.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    }
  }
  std::vector<uint8_t> mask(pts.size(), 1);
  for (size_t i = 0; i < mask.size(); i += 7) mask[i] = 0;
  const double voxel = 0.4;
  struct Ref {
    uint32_t slot;
    double d2;
  };
  std::map<std::tuple<int, int, int>, Ref> cells;
  std::vector<uint32_t> kept;
  std::vector<int32_t> by(pts.size(), -1);
  for (uint32_t i = 0; i < pts.size(); ++i) {
    if (!mask[i] || !pts[i].allFinite()) continue;
    const Eigen::Vector3d c = (pts[i] * (1.0 / voxel)).array().floor();  // as voxelKeyOf
    const auto key = std::make_tuple(int(c.x()), int(c.y()), int(c.z()));
    const double d2 = (pts[i] - (c.array() + 0.5).matrix() * voxel).squaredNorm();
    auto it = cells.find(key);
    if (it == cells.end()) {
      cells[key] = Ref{uint32_t(kept.size()), d2};
      by[i] = int32_t(kept.size());
      kept.push_back(i);
      continue;
    }
    by[i] = int32_t(it->second.slot);
    if (d2 < it->second.d2) {
      it->second.d2 = d2;
      kept[it->second.slot] = i;
    }
  }
  VoxelDownsampler ds;
  for (int round = 0; round < 2; ++round) {  // the second reuses the tables
    const Downsampled d = ds.run(pts, voxel, &mask);
    REQUIRE(d.kept == kept);
    REQUIRE(d.represented_by == by);
  }
  REQUIRE(kept.size() > 1000);
}
