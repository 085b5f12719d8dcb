#pragma once
// Long-term map: hashed root voxels, each an octree that subdivides until its points are planar,
// with plane parameters and their uncertainty propagated from per-point covariances (VoxelMap,
// Yuan et al. 2022). Matching returns the most probable plane for a query point.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace stlio {

struct VoxelMapConfig {
  double voxel_size = 1.0;              // root voxel edge, m
  int max_layer = 3;                    // octree depth below the root (0 = root only)
  int min_points_to_fit = 5;            // points a node needs before a plane fit
  double planarity_threshold = 0.0025;  // smallest eigenvalue (m^2) below which a node is a plane
  int max_points_per_plane = 1000;      // a plane with this many points is frozen (no more refits)
  // Cap on root voxels: at the end of insert() the least recently updated are dropped (a point
  // routed to a voxel updates it). About 4-5 KB per voxel in a street scene.
  size_t max_voxels = 50000;
  double sigma_gate = 3.0;  // match gate: |distance| < sigma_gate * residual sigma
  // Forgetting what passing objects leave (walkers' legs beside a floor, a car's flank): a leaf
  // whose points came from fewer than confirm_scans scans, and that has had no point for
  // forget_after insert() calls (scans), is dropped, and so is a voxel left with nothing.
  // Surfaces the sensor keeps seeing are confirmed within a second; a walker stays in a leaf
  // for a few scans, so 3 kept most traces (600 s of street_walk VLP-16: M_v 81 MB at 3, 58 MB at
  // 10, ATE unchanged). forget_after 0 = never forget.
  int confirm_scans = 10;
  uint32_t forget_after = 100;
};

struct PointWithCov {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world frame
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();    // world frame, m^2
};

struct Plane {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, largest-magnitude component > 0
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  // of (normal, center)
  double min_eigenvalue = 0;  // of the point scatter, m^2
  // sqrt of the largest scatter eigenvalue, m: the plane's in-plane extent. match() ignores a
  // plane for points farther than sigma_gate * radius from its centre along it (VoxelMap's gate),
  // so a small patch does not claim the whole voxel.
  double radius = 0;
  int points = 0;
  // Distinct insert() calls (scans) that gave the plane its points, as of its last fit: a
  // surface held over several scans, not the trace of one.
  int scans = 0;
};

struct PlaneMatch {
  Plane plane;
  double distance = 0;  // signed, n . (p - c), m
  double sigma = 0;     // std of the residual: plane and point uncertainty, m
};

// Fits a plane to points with covariances; std::nullopt when fewer than 3 points, when the scatter
// is not planar within `planarity_threshold`, or when the normal is undetermined (collinear or
// coincident points). The covariance is VoxelMap's first-order propagation of the points'
// covariances. Deterministic for a given point order. Exposed for tests and for reuse.
std::optional<Plane> fitPlane(const std::vector<PointWithCov>& points, double planarity_threshold);

class VoxelMap {
 public:
  explicit VoxelMap(const VoxelMapConfig& config);
  ~VoxelMap();
  VoxelMap(VoxelMap&&) noexcept;
  VoxelMap& operator=(VoxelMap&&) noexcept;

  // Adds world points (non-finite ones are skipped). A node is fitted when it reaches
  // min_points_to_fit; afterwards a leaf is refitted at the end of a batch once its point count
  // has grown by 1/16 since its last fit (every batch while young). A plane that stops being
  // planar splits, pushing down the points it still holds: all of them until a fit has
  // confirmed it with 50 points (or 2 * min_points_to_fit), then those since its last refit.
  // Deterministic: the result depends only on the sequence of inputs.
  // One call per scan: Plane::scans counts the calls.
  void insert(const std::vector<PointWithCov>& points);
  // The most probable plane near p (its root voxel, and the neighbour voxel toward p's position
  // in it when p lies within a quarter voxel of a face), gated by sigma_gate on the residual and
  // by sigma_gate * radius on the in-plane distance; std::nullopt when none. Allocation-free;
  // const calls may run concurrently (no insert at the same time).
  std::optional<PlaneMatch> match(const PointWithCov& p) const;

  size_t voxelCount() const;
  size_t planeCount() const;
  size_t nodeCount() const;  // octree nodes over all root voxels, O(voxels)
  // Heap the map holds (an estimate from capacities: hash buckets, octrees, their points).
  // Walks every octree: O(nodes), for status reports, not for every scan.
  size_t memoryBytes() const;
  const VoxelMapConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
