#pragma once
// The ground test's settings (long_term_surface.hpp), apart from it so that the consistency
// config does not pull the voxel map and the filter into every user.

namespace stlio {

struct LongTermSurfaceConfig {
  int min_scans = 2;  // Plane::scans the plane needs; 0: the test is off
  // |point-to-plane distance| at most this many residual sigmas (VoxelMap's own match gate,
  // map.sigma_gate, bounds it from above).
  double max_sigma = 2.0;
  double max_tilt = 0.436;  // rad (25 deg): the plane's normal this close to world z; >= pi/2: any
  double min_depth = 1.0;   // m: the point at least this far below the body (IMU) origin
};

}  // namespace stlio
