#pragma once
// The short-term static voxel map M_scc of the spatial consistency check: which small voxels
// near the sensor held static points lately. A voxel counts as static once it has gathered
// `min_points` static points from at least `min_scans` scans within the last
// `lifetime_seconds`; each scan's contribution expires whole after that long, so a voxel seen
// static once long ago is not static now (the authors' code marks voxels static on first touch
// and never forgets them). The scan count keeps moving objects out: the few of their points the
// 4-D test misses fall in a small voxel for a scan or two (a walker crosses 0.2 m in 0.15 s),
// while a static surface is seen in it scan after scan.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace stlio {

struct ShortTermStaticMapConfig {
  double voxel_size = 0.2;        // m
  double lifetime_seconds = 2.0;  // a scan's points count for this long
  int min_points = 5;             // static points within the lifetime for a static voxel
  int min_scans = 5;              // ... from this many distinct scans (at most 64)
  double max_range = 40.0;        // m from the sensor; farther points are not kept
  // max_range / voxel_size at most: a scan lists its voxels as 16-bit offsets from the sensor's
  // (32767, less a voxel each for a point at max_range and the sensor rounding down).
  static constexpr double kMaxRangeVoxels = 32765;
  size_t max_voxels = 2000000;  // hard cap: points that would need a new voxel are refused
};

class ShortTermStaticMap {
 public:
  // Throws std::invalid_argument on a non-positive size, lifetime, range or count.
  explicit ShortTermStaticMap(const ShortTermStaticMapConfig& config = {});
  ~ShortTermStaticMap();
  ShortTermStaticMap(ShortTermStaticMap&&) noexcept;
  ShortTermStaticMap& operator=(ShortTermStaticMap&&) noexcept;

  // Drops the scans older than now - lifetime, then adds this scan's static world points
  // (those within max_range of `sensor`; non-finite ones are skipped). Scans come in time order.
  void update(double now, const Eigen::Vector3d& sensor,
              const std::vector<Eigen::Vector3d>& static_points);
  void expire(double now);

  bool isStatic(const Eigen::Vector3d& p) const;
  // Voxel key arithmetic shared with callers that count a cluster's voxels.
  double voxelSize() const { return config_.voxel_size; }

  size_t voxelCount() const;        // voxels with any live point
  size_t staticVoxelCount() const;  // of them, static
  size_t refusedPoints() const;     // static points refused at the voxel cap, ever
  const ShortTermStaticMapConfig& config() const { return config_; }

 private:
  struct Impl;
  ShortTermStaticMapConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
