#pragma once
// Iterated EKF update with point-to-plane residuals against the voxel map. Each iteration
// re-matches every point with the current pose iterate; a selector may decide, per iteration and
// per point, which points give residuals (the dynamic-aware registration plugs in here).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <vector>

#include "stlio/core/filter_state.hpp"
#include "stlio/core/vehicle_prior.hpp"
#include "stlio/core/voxel_map.hpp"

namespace stlio {

struct RegistrationPoint {
  Eigen::Vector3d body = Eigen::Vector3d::Zero();      // undistorted, body frame at scan end
  Eigen::Matrix3d body_cov = Eigen::Matrix3d::Zero();  // measurement covariance, body frame
};

struct IekfOptions {
  int max_iterations = 5;
  double convergence_rotation = 1e-4;     // rad
  double convergence_translation = 1e-3;  // m
  int min_matches = 20;
  VehiclePriorConfig vehicle;                      // off unless enabled
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  // the latest gyro reading, for the prior
};

// Called at the start of every iteration with the pose iterate; sets use[i] = 0 to keep point i
// out of this iteration's residuals. `use` arrives all ones.
using PointSelector = std::function<void(int iteration, const Eigen::Isometry3d& world_T_body,
                                         std::vector<uint8_t>& use)>;

struct IekfResult {
  bool updated = false;  // false: too few matches, the prior is kept
  int iterations = 0;
  int matched = 0;                 // residuals in the last iteration
  double degeneracy_rotation = 0;  // smallest eigenvalue of the information blocks
  double degeneracy_position = 0;
  double condition_rotation = 0;  // largest / smallest eigenvalue: rises when degenerate
  double condition_position = 0;
  std::vector<uint8_t> matched_mask;  // per point, matched in the last iteration
};

// Updates `state` (mean and covariance) in place; `state` is the propagated prior on entry.
IekfResult iekfUpdate(FilterState& state, const std::vector<RegistrationPoint>& points,
                      const VoxelMap& map, const IekfOptions& options,
                      const PointSelector& selector = {});

}  // namespace stlio
