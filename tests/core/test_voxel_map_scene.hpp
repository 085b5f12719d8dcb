#pragma once
// Synthetic scenes for the voxel map tests: measured points on axis-aligned rectangles with the
// range-bearing noise model, and a room scanned four times.
#include <Eigen/Cholesky>
#include <cstdint>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"

namespace stlio::voxel_map_test {

constexpr double kRangeSigma = 0.01, kBearingSigma = 0.001;

// A measured point: its covariance from the range-bearing model as seen from `sensor` (no
// rotation between LiDAR and world here), its position drawn from that covariance.
inline PointWithCov measure(const Eigen::Vector3d& truth, const Eigen::Vector3d& sensor,
                            std::mt19937& rng) {
  std::normal_distribution<double> gauss;
  PointWithCov p;
  p.cov = rangeBearingCovariance(truth - sensor, kRangeSigma, kBearingSigma);
  const Eigen::Matrix3d l = p.cov.llt().matrixL();
  p.point = truth + l * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
  return p;
}

// Measured points on the axis-aligned rectangle {axis = at} x [lo, hi] in the two other axes.
inline std::vector<PointWithCov> rectangle(int axis, double at, const Eigen::Vector2d& lo,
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

inline void append(std::vector<PointWithCov>& to, const std::vector<PointWithCov>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Where the corner voxel is scanned from.
inline Eigen::Vector3d cornerSensor() { return {3, 0.5, 1.2}; }

// A floor (z = 0.3) meeting a wall (x = 0.4) inside the single root voxel [0, 1)^3, 2.5 cm apart.
inline std::vector<PointWithCov> cornerPoints(std::mt19937& rng) {
  const Eigen::Vector3d sensor = cornerSensor();
  std::vector<PointWithCov> points =
      rectangle(2, 0.3, {0.42, 0.03}, {0.97, 0.97}, 0.025, sensor, rng);
  append(points, rectangle(0, 0.4, {0.03, 0.32}, {0.97, 0.97}, 0.025, sensor, rng));
  return points;
}

// Where the room is scanned from, and the queries' noise is modelled from.
inline Eigen::Vector3d roomSensor() { return {4, 4, 1.5}; }

// A room: floor z = 0.3 and walls x = 0.4, y = 0.45, x = 7.6 (kept off voxel faces), scanned
// from the middle. Returned as four batches, like four scans.
inline std::vector<std::vector<PointWithCov>> roomScans(uint32_t seed) {
  const Eigen::Vector3d sensor = roomSensor();
  std::mt19937 rng(seed);
  std::vector<std::vector<PointWithCov>> scans(4);
  for (int s = 0; s < 4; ++s) {
    const double shift = 0.025 * s;  // each scan samples the surfaces at different places
    std::vector<PointWithCov>& scan = scans[s];
    append(scan, rectangle(2, 0.3, {0.4 + shift, 0.45 + shift}, {7.6, 7.6}, 0.1, sensor, rng));
    append(scan, rectangle(0, 0.4, {0.45 + shift, 0.3 + shift}, {7.6, 2.8}, 0.1, sensor, rng));
    append(scan, rectangle(0, 7.6, {0.45 + shift, 0.3 + shift}, {7.6, 2.8}, 0.1, sensor, rng));
    append(scan, rectangle(1, 0.45, {0.3 + shift, 0.4 + shift}, {2.8, 7.6}, 0.1, sensor, rng));
  }
  return scans;
}

inline VoxelMap roomMap(VoxelMapConfig config = {}) {
  VoxelMap map(config);
  for (const auto& scan : roomScans(1)) map.insert(scan);
  return map;
}

inline PointWithCov query(const Eigen::Vector3d& p) {
  return {p, rangeBearingCovariance(p - roomSensor(), kRangeSigma, kBearingSigma)};
}

}  // namespace stlio::voxel_map_test
