#pragma once
// Labels from the downsampled scan back to every raw point. Near the edge of a region of
// `focus` class (the unstable points: moving objects), a raw point takes the label of the
// nearest downsampled point among its own voxel's and the 26 voxels' around it, so an object's
// edge follows the points rather than the voxel grid. Elsewhere (most of a scan) the search is
// skipped and the voxel's own representative labels its points.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "stlio/core/voxel_downsample.hpp"

namespace stlio {

// `points`: the cloud the downsampler ran on (same frame), `ds` its result at edge `voxel`,
// `classes` one small integer per kept point (the labels to spread). Returns, per point, the
// index into ds.kept of the point that labels it, or -1 where ds.represented_by is -1.
std::vector<int32_t> nearestRepresentatives(const std::vector<Eigen::Vector3d>& points,
                                            const Downsampled& ds, double voxel,
                                            const std::vector<uint8_t>& classes, uint8_t focus);

// The same, with the voxel table of the downsampler whose last run made `ds` (its voxel edge is
// the one searched): no table of the kept voxels is built. Throws std::invalid_argument when
// that run kept another count of points.
std::vector<int32_t> nearestRepresentatives(const std::vector<Eigen::Vector3d>& points,
                                            const Downsampled& ds, const VoxelDownsampler& made_ds,
                                            const std::vector<uint8_t>& classes, uint8_t focus);

}  // namespace stlio
