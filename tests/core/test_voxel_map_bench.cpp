// Timing of the voxel map on scan-sized input. Hidden ("[.bench]"): run it explicitly, in a
// Release build, with  test_core "[.bench]"
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"

using namespace stlio;

namespace {

// A street: a ground plane and building facades on both sides, with cross walls, scanned from a
// sensor driving along x. Points are spread over a 30 m range like a downsampled scan.
std::vector<PointWithCov> streetScan(const Eigen::Vector3d& sensor, int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> along(-30, 30), height(0.2, 8), side(-12, 12);
  std::uniform_int_distribution<int> surface(0, 3);
  std::normal_distribution<double> gauss;
  std::vector<PointWithCov> scan;
  scan.reserve(count);
  while (static_cast<int>(scan.size()) < count) {
    Eigen::Vector3d t;
    switch (surface(rng)) {
      case 0:
      case 1:  // ground
        t = Eigen::Vector3d(sensor.x() + along(rng), side(rng), 0.13);
        break;
      case 2:  // facades at y = +-12.3
        t = Eigen::Vector3d(sensor.x() + along(rng), gauss(rng) > 0 ? 12.3 : -12.3, height(rng));
        break;
      default: {  // cross walls every 9 m between the facades
        const double x = std::floor((sensor.x() + along(rng)) / 9) * 9 + 0.41;
        t = Eigen::Vector3d(x, side(rng), height(rng));
      }
    }
    PointWithCov p;
    p.cov = rangeBearingCovariance(t - sensor, 0.02, 0.0017);
    p.point = t + p.cov.llt().matrixL() * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    scan.push_back(p);
  }
  return scan;
}

template <class F>
double milliseconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST_CASE("voxel map timing: 10k-point scans", "[.bench]") {
  constexpr int kPoints = 10000;
  std::mt19937 rng(1);
  VoxelMapConfig config;

  std::vector<double> empty_insert;
  for (int r = 0; r < 5; ++r) {
    VoxelMap map(config);
    const std::vector<PointWithCov> scan = streetScan(Eigen::Vector3d(0, 0, 1.8), kPoints, rng);
    empty_insert.push_back(milliseconds([&] { map.insert(scan); }));
  }

  // Steady state: the map built from 40 scans along 20 m, then further scans inserted and
  // matched (5 passes over each scan, like 5 filter iterations).
  VoxelMap map(config);
  double x = 0;
  for (int s = 0; s < 40; ++s, x += 0.5) map.insert(streetScan({x, 0, 1.8}, kPoints, rng));
  std::vector<double> insert_ms, match_ms;
  int matched = 0, queried = 0;
  for (int s = 0; s < 10; ++s, x += 0.5) {
    const std::vector<PointWithCov> scan = streetScan({x, 0, 1.8}, kPoints, rng);
    for (int pass = 0; pass < 5; ++pass) {
      match_ms.push_back(milliseconds([&] {
        for (const PointWithCov& p : scan) {
          const std::optional<PlaneMatch> m = map.match(p);
          matched += m.has_value();
        }
      }));
      queried += kPoints;
    }
    insert_ms.push_back(milliseconds([&] { map.insert(scan); }));
  }
  std::printf(
      "voxel map, %d points per scan: insert into an empty map %.2f ms, insert into a %zu-voxel "
      "map %.2f ms, %d matches %.2f ms (median); %zu planes, %.1f %% matched\n",
      kPoints, median(empty_insert), map.voxelCount(), median(insert_ms), kPoints,
      median(match_ms), map.planeCount(), 100.0 * matched / queried);
  CHECK(matched > 0.8 * queried);
}
