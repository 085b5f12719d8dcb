#include "stlio/core/spatio_temporal_normal.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace stlio {

SpatioTemporalNormal spatioTemporalNormal(const Eigen::Vector3d& query_point, double query_time,
                                          const std::vector<Neighbour>& neighbours,
                                          const SpatioTemporalNormalConfig& config) {
  SpatioTemporalNormal result;
  const double gate2 = config.max_distance * config.max_distance;
  const auto gated = [&](const Neighbour& nb) {
    return (nb.point - query_point).squaredNorm() <= gate2 && std::isfinite(nb.time);
  };

  // First pass: count, distinct frames and the mean, relative to the query (which is the
  // origin, so it adds nothing to the sum but one to the count).
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < neighbours.size(); ++i) {
    const Neighbour& nb = neighbours[i];
    if (!gated(nb)) continue;
    ++result.neighbours;
    // Quadratic, but neighbourhoods are tens of points and this needs no allocation.
    bool seen = false;
    for (size_t j = 0; j < i && !seen; ++j)
      seen = neighbours[j].frame_id == nb.frame_id && gated(neighbours[j]);
    if (!seen) ++result.frames;
    sum.head<3>() += nb.point - query_point;
    sum(3) += config.time_scale * (nb.time - query_time);
  }
  if (result.neighbours < config.min_neighbours || result.frames < config.min_frames) return result;
  const double count = result.neighbours + 1.0;
  const Eigen::Vector4d mean = sum / count;

  // Second pass: the covariance about the mean (two passes keep small spreads accurate).
  Eigen::Matrix4d cov = mean * mean.transpose();  // the query's own term: (0 - mean)(0 - mean)^T
  for (const Neighbour& nb : neighbours) {
    if (!gated(nb)) continue;
    Eigen::Vector4d v;
    v.head<3>() = nb.point - query_point;
    v(3) = config.time_scale * (nb.time - query_time);
    v -= mean;
    cov += v * v.transpose();
  }
  cov /= count;
  const double min_std = config.time_scale * config.min_time_std;
  if (!(cov(3, 3) > min_std * min_std)) return result;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(cov);
  if (eig.info() != Eigen::Success) return result;
  Eigen::Vector4d n = eig.eigenvectors().col(0).normalized();  // eigenvalues are ascending
  if (n(3) < 0) n = -n;  // the sign is arbitrary; fix it so results compare exactly
  result.normal = n;
  result.d_abs = std::abs(n(3));
  result.reliable = true;
  return result;
}

}  // namespace stlio
