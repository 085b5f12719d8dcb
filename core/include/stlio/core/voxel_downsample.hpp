#pragma once
// Voxel-grid downsampling that keeps one real point per voxel (the one nearest the voxel centre,
// so its time and measurement noise stay meaningful) and remembers, for every input point, which
// kept point stands for it.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace stlio {

struct Downsampled {
  std::vector<uint32_t> kept;           // indices of the kept points in the input, first-seen order
  std::vector<int32_t> represented_by;  // per input point: index into `kept`, -1 if skipped
};

// Keeps its hash table between calls: every scan reuses the memory of the last.
class VoxelDownsampler {
 public:
  VoxelDownsampler();
  ~VoxelDownsampler();
  VoxelDownsampler(VoxelDownsampler&&) noexcept;
  VoxelDownsampler& operator=(VoxelDownsampler&&) noexcept;

  // `mask` (optional, same size as points): only points with mask[i] != 0 take part; non-finite
  // points never do.
  Downsampled run(const std::vector<Eigen::Vector3d>& points, double voxel,
                  const std::vector<uint8_t>* mask = nullptr);

  // Of the last run: the index into `kept` of voxel (x, y, z) (floor(point / voxel) per axis),
  // or -1 where it kept no point; the voxel edge and the count of points kept. The table is the
  // run's own, so whoever needs the kept voxels by key need not build one.
  int32_t keptAt(int32_t x, int32_t y, int32_t z) const;
  double lastVoxel() const;
  size_t lastKept() const;

 private:
  struct Table;
  std::unique_ptr<Table> table_;
};

// One-off convenience.
Downsampled voxelDownsample(const std::vector<Eigen::Vector3d>& points, double voxel,
                            const std::vector<uint8_t>* mask = nullptr);

}  // namespace stlio
