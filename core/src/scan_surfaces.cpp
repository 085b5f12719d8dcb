#include "scan_surfaces.hpp"

#include <Eigen/Eigenvalues>

namespace stlio {

void ScanSurfaces::build(const std::vector<Eigen::Vector3d>& points, double cell) {
  cell_ = cell;
  inverse_cell_ = 1.0 / cell;
  index_.clear();
  cells_.clear();
  for (const Eigen::Vector3d& p : points) {
    const std::optional<VoxelKey> k = voxelKeyOf(p, inverse_cell_);
    if (!k) continue;
    const auto [it, made] = index_.try_emplace(*k, static_cast<uint32_t>(cells_.size()));
    if (made) cells_.emplace_back();
    CellMoments& m = cells_[it->second];
    const Eigen::Vector3d v = p - (Eigen::Vector3d(k->x, k->y, k->z).array() + 0.5).matrix() * cell;
    m.count += 1;
    m.sum += v;
    m.outer.noalias() += v * v.transpose();
  }
}

std::optional<Eigen::Vector3d> ScanSurfaces::normalAt(const Eigen::Vector3d& p, int min_points,
                                                      double max_flatness) const {
  const std::optional<VoxelKey> base =
      voxelKeyOf(p - Eigen::Vector3d::Constant(0.5 * cell_), inverse_cell_);
  if (!base) return std::nullopt;
  // Moments about p: sum (v + s)(v + s)^T with s = centre - p.
  double count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (int32_t dx = 0; dx <= 1; ++dx)
    for (int32_t dy = 0; dy <= 1; ++dy)
      for (int32_t dz = 0; dz <= 1; ++dz) {
        const VoxelKey k{base->x + dx, base->y + dy, base->z + dz};
        const auto it = index_.find(k);
        if (it == index_.end()) continue;
        const CellMoments& m = cells_[it->second];
        const Eigen::Vector3d s =
            (Eigen::Vector3d(k.x, k.y, k.z).array() + 0.5).matrix() * cell_ - p;
        count += m.count;
        sum += m.sum + m.count * s;
        outer +=
            m.outer + s * m.sum.transpose() + m.sum * s.transpose() + m.count * s * s.transpose();
      }
  if (count < min_points) return std::nullopt;
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Matrix3d covariance = outer / count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(covariance);
  const Eigen::Vector3d values = eig.eigenvalues();  // increasing
  if (!(values(0) <= max_flatness * values(1))) return std::nullopt;
  return eig.eigenvectors().col(0).normalized();
}

}  // namespace stlio
