#pragma once
// A false-positive test of the map-building stage against the long-term map M_v: an UNSTABLE
// point lying on the ground as M_v has held it over several scans is STATIC. Its neighbourhood
// in M_t moved (a vehicle or a walker passed over it: the road behind a car, the floor a truck
// has just uncovered), the ground it lies on did not. The SCC's short-term map cannot tell such
// points: they are flagged scan after scan, so their voxels never become static there.
//
// Only ground-like planes count (near-horizontal, well below the sensor): the top of a head or a
// car roof moving along itself, and the flank of a walker beside the sensor, also leave planes
// in M_v that their later points lie on (the aperture problem), and with any plane the test
// cost the VLP-16 street walk 12 points of DA.
//
// It changes the labels, M_scc and the static map only, never the registration: giving these points
// residuals in the degenerate tunnel tilted the estimate a little every scan (pitch drift 0.9 ->
// 1.4 deg over 60 s, error 0.2-0.3 -> 1.3-2.1 % of the path on four seeds).
#include <Eigen/Geometry>
#include <vector>

#include "stlio/core/iekf_update.hpp"
#include "stlio/core/long_term_surface_config.hpp"
#include "stlio/core/stability_classifier.hpp"
#include "stlio/core/voxel_map.hpp"

namespace stlio {

// Sets every kUnstable entry of `stability` whose point (body frame; at world_T_body, its
// covariance rotated by it) lies on such a plane of `map` to kStable; returns how many.
// `points` and `stability` are the downsampled scan's, one each. Parallel; deterministic.
int returnLongTermSurfaces(const VoxelMap& map, const Eigen::Isometry3d& world_T_body,
                           const std::vector<RegistrationPoint>& points,
                           const LongTermSurfaceConfig& config, std::vector<Stability>& stability);

}  // namespace stlio
