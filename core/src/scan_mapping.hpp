#pragma once
// The last step of Lio and PosedMapping alike: the map-building stage on a scan at its final
// pose, its labels filed per input point and its delta, counts and time in the result.
#include <Eigen/Geometry>
#include <vector>

#include "stlio/core/lio.hpp"

namespace stlio {

void mapScan(StaticMapping& mapping, const Scan& scan, const Eigen::Isometry3d& world_T_body,
             const std::vector<Eigen::Vector3d>& body, const Downsampled& ds,
             const VoxelDownsampler& made_ds, const std::vector<Stability>* stability,
             ScanResult& result);

}  // namespace stlio
