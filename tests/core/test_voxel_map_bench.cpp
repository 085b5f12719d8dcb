// Timing of the voxel map on scan-sized input. Hidden ("[.bench]"): run it explicitly, in a
// Release build, with  test_core "[.bench]"
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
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

// The same points in a spinning LiDAR's firing order (azimuth steps of 0.2 deg, each a vertical
// fan), which voxel downsampling keeps: consecutive points then fall in nearby voxels.
std::vector<PointWithCov> inScanOrder(std::vector<PointWithCov> scan,
                                      const Eigen::Vector3d& sensor) {
  constexpr double kAzimuthStep = 0.2 * 3.14159265358979323846 / 180;
  const auto order = [&](const PointWithCov& p) {
    const Eigen::Vector3d d = p.point - sensor;
    const double azimuth_step = std::floor(std::atan2(d.y(), d.x()) / kAzimuthStep);
    return std::make_pair(azimuth_step, std::atan2(d.z(), d.head<2>().norm()));
  };
  std::stable_sort(scan.begin(), scan.end(), [&](const PointWithCov& a, const PointWithCov& b) {
    return order(a) < order(b);
  });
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

  // Steady state: the map built from 40 scans along 20 m, then further scans matched (5 passes,
  // like 5 filter iterations; random order and scan order) and inserted (alternately in either
  // order).
  VoxelMap map(config);
  double x = 0;
  for (int s = 0; s < 40; ++s, x += 0.5) map.insert(streetScan({x, 0, 1.8}, kPoints, rng));
  std::vector<double> insert_ms[2], match_ms[2];
  int matched = 0, queried = 0;
  for (int s = 0; s < 20; ++s, x += 0.5) {
    const Eigen::Vector3d sensor(x, 0, 1.8);
    const std::vector<PointWithCov> random_order = streetScan(sensor, kPoints, rng);
    const std::vector<PointWithCov> scan_order = inScanOrder(random_order, sensor);
    for (int order = 0; order < 2; ++order) {
      const std::vector<PointWithCov>& scan = order ? scan_order : random_order;
      for (int pass = 0; pass < 5; ++pass) {
        match_ms[order].push_back(milliseconds([&] {
          for (const PointWithCov& p : scan) {
            const std::optional<PlaneMatch> m = map.match(p);
            matched += m.has_value();
          }
        }));
        queried += kPoints;
      }
    }
    insert_ms[s % 2].push_back(
        milliseconds([&] { map.insert(s % 2 ? scan_order : random_order); }));
  }
  std::printf(
      "voxel map, %d points per scan (median ms): insert into an empty map %.2f; into a %zu-voxel "
      "map %.2f (random order) %.2f (scan order); %d matches %.2f (random order) %.2f (scan "
      "order); %zu planes, %.1f %% matched\n",
      kPoints, median(empty_insert), map.voxelCount(), median(insert_ms[0]), median(insert_ms[1]),
      kPoints, median(match_ms[0]), median(match_ms[1]), map.planeCount(),
      100.0 * matched / queried);
  CHECK(matched > 0.8 * queried);
}
