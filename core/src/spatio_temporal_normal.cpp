#include "stlio/core/spatio_temporal_normal.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace stlio {
namespace {

// LDL^T factors of a symmetric 4x4 matrix, written out and without square roots: Eigen's
// pivoting LDLT spends most of its time on the generality this hot path (one call or two per
// point and iteration) never needs. False unless the matrix is positive definite (every pivot
// > 0).
struct Ldlt4 {
  double l[4][4] = {};  // unit lower triangle, below the diagonal
  double inverse_d[4] = {};

  bool factor(const Eigen::Matrix4d& a) {
    double d[4];
    for (int j = 0; j < 4; ++j) {
      double dj = a(j, j);
      for (int k = 0; k < j; ++k) dj -= l[j][k] * l[j][k] * d[k];
      if (!(dj > 0)) return false;  // also NaN
      d[j] = dj;
      inverse_d[j] = 1.0 / dj;
      for (int i = j + 1; i < 4; ++i) {
        double s = a(i, j);
        for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k] * d[k];
        l[i][j] = s * inverse_d[j];
      }
    }
    return true;
  }

  Eigen::Vector4d solve(const Eigen::Vector4d& b) const {  // (L D L^T)^-1 b
    double y[4];
    for (int i = 0; i < 4; ++i) {
      double s = b(i);
      for (int k = 0; k < i; ++k) s -= l[i][k] * y[k];
      y[i] = s;
    }
    Eigen::Vector4d x;
    for (int i = 3; i >= 0; --i) {
      double s = y[i] * inverse_d[i];
      for (int k = i + 1; k < 4; ++k) s -= l[k][i] * x(k);
      x(i) = s;
    }
    return x;
  }
};

// The smallest eigenpair of a symmetric positive definite 4x4 matrix by inverse iteration, about
// three times faster than the full eigensolver this is the hot path of. The answer is certified:
// the residual |C x - l x| must be small and C - (l - tol) I must still be positive definite
// (no smaller eigenvalue exists); otherwise false, and the caller solves in full.
bool smallestEigenpair(const Eigen::Matrix4d& c, Eigen::Vector4d* vector, double* value) {
  const double scale = c.trace();
  if (!(scale > 0)) return false;
  Ldlt4 factor;
  if (!factor.factor(c)) return false;
  // Each step scales x by at most 1 / l: normalised every third step, it stays far from overflow
  // for any l the factorisation accepts (and a non-finite x fails the residual test below).
  Eigen::Vector4d x(0.5, 0.5, 0.5, 0.5);
  for (int k = 1; k <= 6; ++k) {
    x = factor.solve(x);
    if (k % 3 == 0) x.normalize();
  }
  const double l = x.dot(c * x);
  const double tol = 1e-9 * scale;
  if (!((c * x - l * x).norm() <= 1e-8 * scale)) return false;
  Ldlt4 shifted;
  if (!shifted.factor(c - (l - tol) * Eigen::Matrix4d::Identity())) return false;
  *vector = x;
  *value = l;
  return true;
}

}  // namespace

NeighbourhoodMoments gatherMoments(const Eigen::Vector3d& origin, double query_time,
                                   const std::vector<Neighbour>& neighbours,
                                   const SpatioTemporalNormalConfig& config) {
  NeighbourhoodMoments m;
  m.origin = origin;
  m.query_time = query_time;
  const double gate2 = config.max_distance * config.max_distance;
  const auto gated = [&](const Neighbour& nb) {
    return (nb.point - origin).squaredNorm() <= gate2 && std::isfinite(nb.time);
  };
  for (size_t i = 0; i < neighbours.size(); ++i) {
    const Neighbour& nb = neighbours[i];
    if (!gated(nb)) continue;
    ++m.neighbours;
    // Quadratic, but neighbourhoods are tens of points and this needs no allocation.
    bool seen = false;
    for (size_t j = 0; j < i && !seen; ++j)
      seen = neighbours[j].frame_id == nb.frame_id && gated(neighbours[j]);
    if (!seen) ++m.frames;
    Eigen::Vector4d v;
    v.head<3>() = nb.point - origin;
    v(3) = config.time_scale * (nb.time - query_time);
    m.sum += v;
    m.sum_outer.noalias() += v * v.transpose();
  }
  return m;
}

SpatioTemporalNormal normalWithQuery(const NeighbourhoodMoments& m,
                                     const Eigen::Vector3d& query_point,
                                     const SpatioTemporalNormalConfig& config) {
  SpatioTemporalNormal result;
  result.neighbours = m.neighbours;
  result.frames = m.frames;
  if (m.neighbours < config.min_neighbours || m.frames < config.min_frames) return result;

  // Raw moments about the origin are exact enough here: the origin lies within the
  // neighbourhood (metres, a window of seconds), so nothing cancels at the scale of the noise.
  Eigen::Vector4d q;
  q.head<3>() = query_point - m.origin;
  q(3) = 0.0;  // the query's own time is the time origin
  const double count = m.neighbours + 1.0;
  const Eigen::Vector4d mean = (m.sum + q) / count;
  Eigen::Matrix4d cov = (m.sum_outer + q * q.transpose()) / count - mean * mean.transpose();
  const double min_std = config.time_scale * config.min_time_std;
  if (!(cov(3, 3) > min_std * min_std)) return result;

  Eigen::Vector4d n;
  double smallest = 0;
  if (!smallestEigenpair(cov, &n, &smallest)) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(cov);
    if (eig.info() != Eigen::Success) return result;
    n = eig.eigenvectors().col(0).normalized();  // eigenvalues are ascending
    smallest = eig.eigenvalues()(0);
  }
  if (!(smallest < config.max_time_residual_share * cov(3, 3))) return result;
  if (n(3) < 0) n = -n;  // the sign is arbitrary; fix it so results compare exactly
  result.normal = n;
  result.residual_variance = std::max(0.0, smallest);
  result.d_abs = std::abs(n(3));
  result.reliable = true;
  return result;
}

SpatioTemporalNormal spatioTemporalNormal(const Eigen::Vector3d& query_point, double query_time,
                                          const std::vector<Neighbour>& neighbours,
                                          const SpatioTemporalNormalConfig& config) {
  return normalWithQuery(gatherMoments(query_point, query_time, neighbours, config), query_point,
                         config);
}

}  // namespace stlio
