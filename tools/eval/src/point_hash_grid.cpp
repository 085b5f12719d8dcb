#include "stlio/eval/point_hash_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stlio::eval {

size_t CellKeyHash::operator()(const CellKey& k) const {
  // The classic spatial-hash primes (Teschner et al. 2003), on 64 bits.
  const auto ux = static_cast<uint64_t>(k.x);
  const auto uy = static_cast<uint64_t>(k.y);
  const auto uz = static_cast<uint64_t>(k.z);
  return static_cast<size_t>((ux * 73856093ULL) ^ (uy * 19349663ULL) ^ (uz * 83492791ULL));
}

PointHashGrid::PointHashGrid(const std::vector<Eigen::Vector3f>& points, double radius)
    : radius_(radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("hash grid radius must be positive and finite");
  }
  std::vector<std::pair<CellKey, uint32_t>> keyed;
  keyed.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    keyed.emplace_back(keyOf(points[i].cast<double>()), static_cast<uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    if (a.first.x != b.first.x) return a.first.x < b.first.x;
    if (a.first.y != b.first.y) return a.first.y < b.first.y;
    return a.first.z < b.first.z;
  });
  points_.reserve(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) {
    const auto index = static_cast<uint32_t>(points_.size());
    points_.push_back(points[keyed[i].second]);
    if (i == 0 || !(keyed[i].first == keyed[i - 1].first)) {
      cells_.emplace(keyed[i].first, Range{index, index + 1});
    } else {
      cells_[keyed[i].first].end = index + 1;
    }
  }
}

CellKey PointHashGrid::keyOf(const Eigen::Vector3d& p) const {
  return {static_cast<int64_t>(std::floor(p.x() / radius_)),
          static_cast<int64_t>(std::floor(p.y() / radius_)),
          static_cast<int64_t>(std::floor(p.z() / radius_))};
}

bool PointHashGrid::hasPointWithin(const Eigen::Vector3f& q) const {
  if (!q.allFinite()) return false;
  const Eigen::Vector3d qd = q.cast<double>();
  const CellKey c = keyOf(qd);
  const double r2 = radius_ * radius_;
  for (int64_t dx = -1; dx <= 1; ++dx) {
    for (int64_t dy = -1; dy <= 1; ++dy) {
      for (int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(CellKey{c.x + dx, c.y + dy, c.z + dz});
        if (it == cells_.end()) continue;
        for (uint32_t k = it->second.begin; k < it->second.end; ++k) {
          if ((points_[k].cast<double>() - qd).squaredNorm() <= r2) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace stlio::eval
