#pragma once
// Object-level consensus within one scan: a point whose surroundings in the same scan are mostly
// moving is taken as moving too. The spatio-temporal normal cannot see motion along a surface
// (the flank of a walker beside the sensor, the side of an overtaking car: the aperture problem),
// but those surfaces sit on objects whose other parts it does see moving.
#include <tsl/robin_map.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "stlio/core/stability_classifier.hpp"
#include "voxel_key.hpp"

namespace stlio {

class ScanConsensus {
 public:
  // Indexes the scan (any fixed frame: the body frame, so one build serves every pose iterate)
  // on a grid of `cell`; each point's surroundings are the 2 x 2 x 2 cells around it.
  void build(const std::vector<Eigen::Vector3d>& points, double cell);
  // out = raw, except that a point not unstable whose surroundings hold at least `min_points`
  // points of which a share >= `share` are unstable becomes unstable.
  void apply(const std::vector<Stability>& raw, double share, int min_points,
             std::vector<Stability>& out);

 private:
  std::vector<uint32_t> cell_of_;               // per point
  std::vector<uint32_t> block_of_;              // per point: its block, UINT32_MAX for none
  std::vector<std::array<int32_t, 8>> blocks_;  // per block: cell indices, -1 for none
  std::vector<uint32_t> total_, unstable_;      // per cell
  // build()'s scratch, kept so that every scan reuses the buckets of the last: cell key -> cell,
  // block key -> block.
  tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> cell_index_, block_index_;
};

}  // namespace stlio
