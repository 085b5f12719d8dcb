#include "stlio/core/label_upsampling.hpp"

#include <tsl/robin_map.h>

#include <limits>
#include <stdexcept>

#include "voxel_key.hpp"

namespace stlio {
namespace {

void checkSizes(const std::vector<Eigen::Vector3d>& points, const Downsampled& ds,
                const std::vector<uint8_t>& classes) {
  if (ds.represented_by.size() != points.size() || classes.size() != ds.kept.size())
    throw std::invalid_argument("nearestRepresentatives: sizes do not match the downsampling");
}

// `keptAt(key)`: the index into ds.kept of the voxel with that key, or -1. Only the voxels of
// the focus class and their neighbours are looked at: in most scans a few hundred of thousands.
template <class KeptAt>
std::vector<int32_t> nearest(const std::vector<Eigen::Vector3d>& points, const Downsampled& ds,
                             double voxel, const std::vector<uint8_t>& classes, uint8_t focus,
                             const KeptAt& keptAt) {
  const double inverse = 1.0 / voxel;
  const auto keyOf = [&](size_t k) { return *voxelKeyOf(points[ds.kept[k]], inverse); };
  const auto forNeighbours = [&](const VoxelKey& c, auto&& f) {
    for (int32_t dx = -1; dx <= 1; ++dx)
      for (int32_t dy = -1; dy <= 1; ++dy)
        for (int32_t dz = -1; dz <= 1; ++dz) {
          const int32_t j = keptAt(VoxelKey{c.x + dx, c.y + dy, c.z + dz});
          if (j >= 0) f(j);
        }
  };
  // Voxels of the focus class next to another class, and those others, are the boundary: their
  // points are searched.
  std::vector<uint8_t> boundary(ds.kept.size(), 0);
  for (size_t k = 0; k < ds.kept.size(); ++k) {
    if (classes[k] != focus) continue;
    forNeighbours(keyOf(k), [&](int32_t j) {
      if (classes[static_cast<size_t>(j)] == focus) return;
      boundary[k] = 1;
      boundary[static_cast<size_t>(j)] = 1;
    });
  }

  // A boundary voxel's neighbours, looked up once for all of its points (a voxel holds several
  // raw points: OS1-128 about 8): CSR lists in forNeighbours' order, so ties resolve as before.
  std::vector<uint32_t> first(ds.kept.size() + 1, 0);
  std::vector<int32_t> neighbours;
  for (size_t k = 0; k < ds.kept.size(); ++k) {
    first[k] = static_cast<uint32_t>(neighbours.size());
    if (boundary[k]) forNeighbours(keyOf(k), [&](int32_t j) { neighbours.push_back(j); });
  }
  first[ds.kept.size()] = static_cast<uint32_t>(neighbours.size());

  std::vector<int32_t> out(ds.represented_by);
  for (size_t i = 0; i < points.size(); ++i) {
    const int32_t own = out[i];
    if (own < 0 || !boundary[static_cast<size_t>(own)]) continue;
    double best = std::numeric_limits<double>::infinity();
    for (uint32_t n = first[static_cast<size_t>(own)]; n < first[static_cast<size_t>(own) + 1];
         ++n) {
      const int32_t j = neighbours[n];
      const double d2 = (points[ds.kept[static_cast<size_t>(j)]] - points[i]).squaredNorm();
      if (d2 < best || (d2 == best && j < out[i])) {
        best = d2;
        out[i] = j;
      }
    }
  }
  return out;
}

}  // namespace

std::vector<int32_t> nearestRepresentatives(const std::vector<Eigen::Vector3d>& points,
                                            const Downsampled& ds, double voxel,
                                            const std::vector<uint8_t>& classes, uint8_t focus) {
  checkSizes(points, ds, classes);
  const double inverse = 1.0 / voxel;
  tsl::robin_map<VoxelKey, int32_t, VoxelKeyHash> by_voxel;
  by_voxel.reserve(ds.kept.size());
  for (size_t k = 0; k < ds.kept.size(); ++k)  // kept points are finite
    by_voxel.emplace(*voxelKeyOf(points[ds.kept[k]], inverse), static_cast<int32_t>(k));
  return nearest(points, ds, voxel, classes, focus, [&](const VoxelKey& key) {
    const auto it = by_voxel.find(key);
    return it == by_voxel.end() ? -1 : it->second;
  });
}

std::vector<int32_t> nearestRepresentatives(const std::vector<Eigen::Vector3d>& points,
                                            const Downsampled& ds, const VoxelDownsampler& made_ds,
                                            const std::vector<uint8_t>& classes, uint8_t focus) {
  checkSizes(points, ds, classes);
  if (made_ds.lastKept() != ds.kept.size())
    throw std::invalid_argument(
        "nearestRepresentatives: the downsampler's last run is not the one that made ds");
  return nearest(points, ds, made_ds.lastVoxel(), classes, focus,
                 [&](const VoxelKey& key) { return made_ds.keptAt(key.x, key.y, key.z); });
}

}  // namespace stlio
