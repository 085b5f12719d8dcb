#pragma once
// Integer voxel coordinates and their hash, shared by the downsampler and the voxel map.
//
// tsl::robin_map sizes its table in powers of two and uses the low bits of the hash, so the hash
// must mix every input bit into them (splitmix64's finaliser); a XOR of prime products is weak
// there for neighbouring cells.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace stlio {

struct VoxelKey {
  int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct VoxelKeyHash {
  size_t operator()(const VoxelKey& k) const noexcept {
    const auto mix = [](uint64_t h) {
      h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
      h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
      return h ^ (h >> 31);
    };
    const uint64_t xy = (uint64_t{static_cast<uint32_t>(k.x)} << 32) | static_cast<uint32_t>(k.y);
    return static_cast<size_t>(mix(xy ^ mix(static_cast<uint32_t>(k.z) + 0x9e3779b97f4a7c15ULL)));
  }
};

// The voxel holding p: floor(p / size). std::nullopt for non-finite points and for coordinates
// beyond +-2^30 voxels, where the conversion to int32_t would be undefined.
constexpr double kVoxelKeyLimit = 1073741824.0;  // 2^30: keys stay below it in magnitude

inline std::optional<VoxelKey> voxelKeyOf(const Eigen::Vector3d& p, double inverse_size) {
  int32_t index[3];
  for (int a = 0; a < 3; ++a) {
    const double s = std::floor(p(a) * inverse_size);
    if (!(std::abs(s) < kVoxelKeyLimit)) return std::nullopt;  // also NaN
    index[a] = static_cast<int32_t>(s);
  }
  return VoxelKey{index[0], index[1], index[2]};
}

}  // namespace stlio
