#pragma once
// The `extrinsic` section: the LiDAR's pose in the IMU (body) frame, as a translation plus either
// roll/pitch/yaw in degrees or a unit quaternion.
#include <Eigen/Geometry>

#include "stlio/run/run_config.hpp"  // ConfigError
#include "stlio/yaml/strict_map.hpp"

namespace stlio::run {

// translation [x, y, z] m (default 0); rpy_deg [roll, pitch, yaw] with R = Rz(yaw) Ry(pitch)
// Rx(roll) (the simulator's convention) or quaternion [x, y, z, w]; both is an error, neither is
// the identity. The section being absent gives the identity.
Eigen::Isometry3d readExtrinsic(yaml::StrictMap m);

}  // namespace stlio::run
