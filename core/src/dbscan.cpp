#include "stlio/core/dbscan.hpp"

#include <tsl/robin_map.h>

#include <stdexcept>

#include "voxel_key.hpp"

namespace stlio {
namespace {

// Points bucketed by eps-sized cells: the eps-ball of a point lies within its 27 cells.
class CellIndex {
 public:
  CellIndex(const std::vector<Eigen::Vector3d>& points, double eps)
      : points_(points), inverse_(1.0 / eps), eps2_(eps * eps), keys_(points.size()) {
    for (uint32_t i = 0; i < points.size(); ++i) {
      const std::optional<VoxelKey> k = voxelKeyOf(points[i], inverse_);
      valid_.push_back(k.has_value());
      if (!k) continue;
      keys_[i] = *k;
      cells_[*k].push_back(i);
    }
  }
  bool valid(uint32_t i) const { return valid_[i]; }
  // The points within eps of point i (itself included), in cell then input order.
  void neighbours(uint32_t i, std::vector<uint32_t>& out) const {
    out.clear();
    const VoxelKey& c = keys_[i];
    for (int32_t dx = -1; dx <= 1; ++dx)
      for (int32_t dy = -1; dy <= 1; ++dy)
        for (int32_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(VoxelKey{c.x + dx, c.y + dy, c.z + dz});
          if (it == cells_.end()) continue;
          for (uint32_t j : it->second)
            if ((points_[j] - points_[i]).squaredNorm() <= eps2_) out.push_back(j);
        }
  }

 private:
  const std::vector<Eigen::Vector3d>& points_;
  double inverse_, eps2_;
  std::vector<VoxelKey> keys_;
  std::vector<bool> valid_;
  tsl::robin_map<VoxelKey, std::vector<uint32_t>, VoxelKeyHash> cells_;
};

}  // namespace

Clustering dbscan(const std::vector<Eigen::Vector3d>& points, const DbscanConfig& config) {
  if (!(config.eps > 0) || config.min_points < 1)
    throw std::invalid_argument("dbscan: eps and min_points must be positive");
  Clustering result;
  result.cluster.assign(points.size(), -1);
  const CellIndex index(points, config.eps);
  const auto min_points = static_cast<size_t>(config.min_points);
  std::vector<uint8_t> visited(points.size(), 0);  // neighbourhood examined
  std::vector<uint32_t> nb, frontier;
  for (uint32_t seed = 0; seed < points.size(); ++seed) {
    if (visited[seed] || result.cluster[seed] >= 0 || !index.valid(seed)) continue;
    visited[seed] = 1;
    index.neighbours(seed, nb);
    if (nb.size() < min_points) continue;  // noise, unless a later cluster reaches it
    const int32_t id = result.count++;
    result.cluster[seed] = id;
    // Breadth-first: every point is queued once, when it is first labelled; a point examined
    // before (a non-core point taken for noise) only gets the label, as a border point.
    frontier.clear();
    const auto claim = [&] {
      for (uint32_t q : nb) {
        if (result.cluster[q] >= 0) continue;
        result.cluster[q] = id;
        if (!visited[q]) frontier.push_back(q);
      }
    };
    claim();
    for (size_t f = 0; f < frontier.size(); ++f) {
      visited[frontier[f]] = 1;
      index.neighbours(frontier[f], nb);
      if (nb.size() >= min_points) claim();
    }
  }
  return result;
}

}  // namespace stlio
