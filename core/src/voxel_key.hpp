#pragma once
// Integer voxel coordinates and their hash (shared by downsampling and the voxel map).
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace stlio {

struct VoxelKey {
  int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct VoxelKeyHash {
  size_t operator()(const VoxelKey& k) const {
    // Large primes (Teschner et al. 2003): cheap and well spread for neighbouring cells.
    return (static_cast<size_t>(static_cast<uint32_t>(k.x)) * 73856093u) ^
           (static_cast<size_t>(static_cast<uint32_t>(k.y)) * 19349669u) ^
           (static_cast<size_t>(static_cast<uint32_t>(k.z)) * 83492791u);
  }
};

inline VoxelKey voxelKeyOf(const Eigen::Vector3d& p, double inverse_size) {
  return {static_cast<int32_t>(std::floor(p.x() * inverse_size)),
          static_cast<int32_t>(std::floor(p.y() * inverse_size)),
          static_cast<int32_t>(std::floor(p.z() * inverse_size))};
}

}  // namespace stlio
