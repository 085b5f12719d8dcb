// Plane fit with VoxelMap's covariance propagation, evaluated from moments.
//
// VoxelMap (Yuan et al. 2022) differentiates the smallest eigenvector u0 of the scatter
// S = 1/N sum (p_i - c)(p_i - c)^T with respect to each point:
//   d u0 / d p_i = sum_{m=1,2} u_m (q'_0 u_m + q'_m u0)^T / (N (l0 - l_m)),   q' = U^T (p_i - c),
// and the centroid by I / N, then sums J_i C_i J_i^T over the points. Expanding that sum, every
// term is a contraction of sum q q^T (x) C_i, sum q (x) C_i or sum C_i with the eigenvectors, and
// those centred sums follow from raw sums kept as points arrive. The result is the same
// first-order covariance VoxelMap computes point by point (tests check it against a literal
// per-point implementation and a Monte-Carlo estimate).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "voxel_map_moments.hpp"

namespace stlio {
namespace voxel_map_detail {
namespace {

// Packed index of the symmetric pair (a, b).
constexpr int kPack[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

// The normal is undetermined when the two smallest eigenvalues coincide (points on a line or at
// one place): the Jacobian divides by their gap. The closed-form eigensolver is only accurate to
// ~sqrt(eps) relative around a double root, hence 1e-6; the scale includes |c|^2 because the sums
// are not centred (their cancellation leaves rounding noise of ~1e-16 |c|^2).
constexpr double kMinRelativeGap = 1e-6;

// w(x, y) . pack(S) = x^T S y for a symmetric S.
Vector6d pairWeights(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  Vector6d w;
  w << x(0) * y(0), x(0) * y(1) + x(1) * y(0), x(0) * y(2) + x(2) * y(0), x(1) * y(1),
      x(1) * y(2) + x(2) * y(1), x(2) * y(2);
  return w;
}

}  // namespace

Vector6d packSymmetric(const Eigen::Matrix3d& m) {
  Vector6d v;
  v << m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2);
  return v;
}

Eigen::Matrix3d unpackSymmetric(const Vector6d& v) {
  Eigen::Matrix3d m;
  m << v(0), v(1), v(2), v(1), v(3), v(4), v(2), v(4), v(5);
  return m;
}

void PlaneMoments::add(const Eigen::Vector3d& x, const Vector6d& cov) {
  Vector6d xx;
  xx << x(0) * x(0), x(0) * x(1), x(0) * x(2), x(1) * x(1), x(1) * x(2), x(2) * x(2);
  ++n_;
  sum_x_ += x;
  sum_xx_ += xx;
  sum_c_ += cov;
  sum_xc_.noalias() += x * cov.transpose();
  sum_xxc_.noalias() += xx * cov.transpose();
}

std::optional<Plane> PlaneMoments::fit(double planarity_threshold) const {
  if (n_ < 3) return std::nullopt;
  const double n = n_;
  const Eigen::Vector3d c = sum_x_ / n;
  const Eigen::Matrix3d scatter = unpackSymmetric(sum_xx_) / n - c * c.transpose();
  // The closed-form 3x3 solver is several times faster than the iterative one and accurate
  // enough here: planes have a smallest eigenvalue well separated from the others.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  // Written as negations so that NaN input is rejected too.
  if (!(lambda(0) < planarity_threshold)) return std::nullopt;
  if (!(lambda(1) - lambda(0) > kMinRelativeGap * (lambda(2) + c.squaredNorm()))) {
    return std::nullopt;
  }
  Eigen::Matrix3d u = eig.eigenvectors();
  // A fixed sign (largest component positive) makes refits of the same surface, and identical
  // inputs, report the same normal. The Jacobians below use this sign, so the normal-centre
  // cross-covariance is consistent with it.
  Eigen::Index largest = 0;
  u.col(0).cwiseAbs().maxCoeff(&largest);
  if (u(largest, 0) < 0) u.col(0) = -u.col(0);

  // Centred sums over q = x - c, packed: tq.row(ab) = sum q_a q_b C, q1.row(a) = sum q_a C.
  Eigen::Matrix<double, 6, 6> tq;
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      tq.row(kPack[a][b]) = sum_xxc_.row(kPack[a][b]) - c(a) * sum_xc_.row(b) -
                            c(b) * sum_xc_.row(a) + c(a) * c(b) * sum_c_.transpose();
    }
  }
  Eigen::Matrix<double, 3, 6> q1;
  for (int a = 0; a < 3; ++a) q1.row(a) = sum_xc_.row(a) - c(a) * sum_c_.transpose();

  // In the eigenbasis, t(ef; gh) = sum q'_e q'_f C'_gh = w(u_e, u_f)^T tq w(u_g, u_h).
  const Eigen::Vector3d u0 = u.col(0), u1 = u.col(1), u2 = u.col(2);
  const Vector6d w00 = pairWeights(u0, u0), w01 = pairWeights(u0, u1), w02 = pairWeights(u0, u2),
                 w11 = pairWeights(u1, u1), w12 = pairWeights(u1, u2), w22 = pairWeights(u2, u2);
  const Vector6d row00 = tq.transpose() * w00;  // t(00; gh) = row00 . w_gh
  const Vector6d col00 = tq * w00;              // t(ef; 00) = w_ef . col00
  const Vector6d col01 = tq * w01, col02 = tq * w02;
  // d u0 = sum_m u_m g_m (q'_0 dp'_m + q'_m dp'_0): the normal moves only along u1 and u2, with
  // cov = g_m g_k sum [q'_0^2 C'_mk + q'_0 q'_k C'_m0 + q'_m q'_0 C'_0k + q'_m q'_k C'_00].
  const double g1 = 1 / (n * (lambda(0) - lambda(1))), g2 = 1 / (n * (lambda(0) - lambda(2)));
  Eigen::Matrix2d tangent;  // covariance of the normal's components along u1, u2
  tangent(0, 0) = g1 * g1 * (row00.dot(w11) + 2 * w01.dot(col01) + w11.dot(col00));
  tangent(1, 1) = g2 * g2 * (row00.dot(w22) + 2 * w02.dot(col02) + w22.dot(col00));
  tangent(0, 1) = tangent(1, 0) =
      g1 * g2 * (row00.dot(w12) + w02.dot(col01) + w01.dot(col02) + w12.dot(col00));
  const Eigen::Matrix<double, 3, 2> u12 = u.rightCols<2>();

  // The centre responds to each point by I / N, so it shares that point's noise with the normal:
  // cov(n, c) = 1/N sum_m g_m u_m (V_0 u_m + V_m u0)^T, V_a = sum q'_a C (symmetric).
  const Eigen::Matrix3d v0 = unpackSymmetric(q1.transpose() * u0);
  const Eigen::Matrix3d v1 = unpackSymmetric(q1.transpose() * u1);
  const Eigen::Matrix3d v2 = unpackSymmetric(q1.transpose() * u2);
  const Eigen::Matrix3d normal_center =
      g1 / n * u1 * (v0 * u1 + v1 * u0).transpose() + g2 / n * u2 * (v0 * u2 + v2 * u0).transpose();

  Plane plane;
  plane.center = c;
  plane.normal = u.col(0);
  plane.cov.topLeftCorner<3, 3>() = u12 * tangent * u12.transpose();
  plane.cov.topRightCorner<3, 3>() = normal_center;
  plane.cov.bottomLeftCorner<3, 3>() = normal_center.transpose();
  plane.cov.bottomRightCorner<3, 3>() = unpackSymmetric(sum_c_) / (n * n);
  plane.min_eigenvalue = std::max(lambda(0), 0.0);
  plane.radius = std::sqrt(std::max(lambda(2), 0.0));
  plane.points = n_;
  return plane;
}

}  // namespace voxel_map_detail

std::optional<Plane> fitPlane(const std::vector<PointWithCov>& points, double planarity_threshold) {
  if (points.size() < 3) return std::nullopt;
  // Sums relative to the first point: raw world coordinates of hundreds of metres would cancel
  // most of the scatter's digits.
  const Eigen::Vector3d origin = points.front().point;
  voxel_map_detail::PlaneMoments moments;
  for (const PointWithCov& p : points) {
    moments.add(p.point - origin, voxel_map_detail::packSymmetric(p.cov));
  }
  std::optional<Plane> plane = moments.fit(planarity_threshold);
  if (plane) plane->center += origin;
  return plane;
}

}  // namespace stlio
