#pragma once
// The LiDAR-inertial odometry pipeline: IMU initialisation and propagation, undistortion to scan
// end, voxel downsampling, IEKF point-to-plane registration against the voxel map, map update.
// Plain data in (IMU samples, scans), plain data out (one result per scan).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stlio/core/dynamic_detector.hpp"
#include "stlio/core/imu.hpp"
#include "stlio/core/imu_init.hpp"
#include "stlio/core/point_label.hpp"
#include "stlio/core/scan.hpp"
#include "stlio/core/static_mapping.hpp"
#include "stlio/core/tracking_health.hpp"
#include "stlio/core/vehicle_prior.hpp"
#include "stlio/core/voxel_map.hpp"

namespace stlio {

struct LioConfig {
  Eigen::Isometry3d body_T_lidar = Eigen::Isometry3d::Identity();  // LiDAR pose in IMU frame
  // Preprocessing (LiDAR frame).
  double min_range = 0.5;         // m; closer points are FILTERED (blind zone: platform, operator)
  double max_range = 100.0;       // m; farther points are FILTERED
  double downsample_voxel = 0.5;  // m, edge of the downsampling grid
  // Measurement noise.
  double range_sigma = 0.02;      // m
  double bearing_sigma = 0.0017;  // rad (~0.1 deg)
  // IMU noise, continuous-time densities.
  double gyro_noise = 1e-3;       // rad/s/sqrt(Hz)
  double accel_noise = 1e-2;      // m/s^2/sqrt(Hz)
  double gyro_bias_walk = 1e-4;   // rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-3;  // m/s^3/sqrt(Hz)
  ImuInitOptions init;
  // Registration.
  int max_iterations = 5;
  double convergence_rotation = 1e-4;     // rad: an iterate step below both ends the loop
  double convergence_translation = 1e-3;  // m
  int min_matches = 20;        // fewer matched points: the scan does not update the state
  VehiclePriorConfig vehicle;  // a ground vehicle's motion prior (vehicle_prior.hpp); off
  VoxelMapConfig map;
  DynamicConfig dynamic;
  StaticMappingConfig mapping;  // spatial consistency check and static map
  HealthConfig health;          // IMU and scan gaps, when tracking is lost
};

// kDegraded: the pose is less certain than usual (too few matches, an IMU or scan gap, a reset);
// kLost: no registration has updated the state for HealthConfig::lost_after s.
enum class LioState { kInitialising, kTracking, kDegraded, kLost };
const char* toString(LioState state);

struct StageTimes {  // wall-clock ms per stage of one scan
  double propagate = 0, undistort = 0, downsample = 0;
  double stability = 0;     // spatio-temporal classification, every iteration summed
  double registration = 0;  // IEKF without the classification
  double map_update = 0;    // M_v and M_t
  double mapping = 0;       // labels to raw points, spatial consistency check, M_scc, static map
  StaticMappingTimes mapping_parts;  // parts of mapping, as StaticMapping measured them
  // The whole scan, measured: map_update and mapping run concurrently, so this is less than
  // the sum of the stages.
  double total = 0;
};

struct ScanResult {
  int64_t header_stamp_ns = 0;  // the input scan's header stamp
  double time = 0;              // absolute s of the pose: the scan's last point
  bool has_pose = false;        // false while initialising
  LioState state = LioState::kInitialising;
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // world frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body frame, bias-corrected
  // Covariance of (rotation, position), both about the world axes: the rotation error is
  // R_true = Exp(d) R, as nav_msgs/Odometry expects (in its own x y z rx ry rz order).
  Eigen::Matrix<double, 6, 6> pose_cov = Eigen::Matrix<double, 6, 6>::Identity();
  // One per input point (Scan::input_point_count), input order: FILTERED outside the range
  // limits, else the final label after the spatial consistency check (StaticMapping); all
  // STATIC in mode off.
  std::vector<uint8_t> labels;
  MapDelta map_delta;           // what this scan changed in the static map
  StaticMappingCounts mapping;  // clusters and their verdicts, map sizes
  // Degeneracy: smallest eigenvalue of the rotation / position blocks of the update's
  // information matrix (H^T R^-1 H); small = weakly constrained directions.
  double degeneracy_rotation = 0, degeneracy_position = 0;
  // Condition numbers (largest / smallest eigenvalue) of the same blocks: scale-free, they rise
  // in featureless stretches (a tunnel: one direction unconstrained).
  double condition_rotation = 0, condition_position = 0;
  int iterations = 0;
  int downsampled_points = 0;
  int matched_points = 0;
  StabilityCounts stability;  // of the downsampled points, as labelled
  StageTimes times;
  std::string message;  // why a scan was not used or is not tracking, initialisation fallback
};

// Heap held by the estimator's maps, bytes (estimates from capacities): what grows with the run
// (the long-term and static maps) apart from what the window bounds (M_t).
struct LioMemory {
  size_t long_term_map = 0;    // M_v (VoxelMapConfig::max_voxels bounds it)
  size_t temporal_window = 0;  // M_t (DynamicConfig::window_seconds bounds it)
  size_t static_map = 0;       // the static map (StaticMapConfig::max_points bounds it)
};
// Walks every map: O(map size), about a millisecond per 10 k voxels; for status, not per scan.
LioMemory memoryOf(const VoxelMap& long_term_map, const DynamicDetector& detector,
                   const StaticMap& static_map);

class Lio {
 public:
  explicit Lio(const LioConfig& config);
  ~Lio();
  Lio(const Lio&) = delete;
  Lio& operator=(const Lio&) = delete;

  // SI units (io::toImuSample), non-decreasing time. Samples older than the last one are ignored
  // and counted.
  void addImu(const ImuSample& sample);
  // Scans are processed in arrival order once IMU data covers their last point.
  void addScan(Scan scan);
  // True when the oldest queued scan can be processed now.
  bool ready() const;
  // Called inside processNext() as soon as a scan's pose is known, before the maps are updated
  // and the map-building stage runs: lets a caller publish odometry without waiting for them.
  // `partial` has the header stamp, time, state, pose, covariance, velocities, registration
  // figures and the times up to the registration; the final stability classification (labels,
  // stability counts), map delta and mapping counts are not made yet. Runs on the caller's thread
  // and must not call back into the Lio.
  using PoseReady = std::function<void(const ScanResult& partial)>;

  // Processes the oldest queued scan (call only when ready()).
  ScanResult processNext(const PoseReady& on_pose = {});
  // Processes the remaining scans that IMU data covers, e.g. at the end of a recording; scans
  // that can never be covered are returned without a pose and with a message.
  std::vector<ScanResult> flush(const PoseReady& on_pose = {});

  size_t queuedScans() const;
  const VoxelMap& map() const;
  const StaticMap& staticMap() const;
  // Walks every map: O(map size), about a millisecond per 10 k voxels; for status, not per scan.
  LioMemory memory() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
