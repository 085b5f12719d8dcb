#pragma once
// Moves every point of a sweep to the body frame at the sweep's end, using the motion recorded
// while propagating through the sweep (each point with its own time).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "stlio/core/imu_propagation.hpp"
#include "stlio/core/scan.hpp"

namespace stlio {

// segments: in time order, covering the sweep (a point before the first segment is placed with
// the first one, after the last with the last). end_rotation/end_position: the body pose at
// scan.end_time. Returns one body-frame point per scan point.
std::vector<Eigen::Vector3d> undistortToEnd(const Scan& scan,
                                            const std::vector<MotionSegment>& segments,
                                            const Eigen::Matrix3d& end_rotation,
                                            const Eigen::Vector3d& end_position,
                                            const Eigen::Isometry3d& body_T_lidar);

}  // namespace stlio
