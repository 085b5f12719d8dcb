#include "stlio/core/iekf_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace stlio {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct NormalEquations {
  Matrix6d HtWH = Matrix6d::Zero();  // over [rotation, position]
  Vector6d HtWr = Vector6d::Zero();
  int count = 0;
};

// Residuals r = n . (R p_b + t - c); dr/d(theta) = -n^T R [p_b]x, dr/dt = n^T. Points are
// matched in parallel into per-point slots, then summed in point order, so the sums (and the
// whole filter) are bit-reproducible whatever the thread count.
struct PointTerm {
  Vector6d h;
  double weight;
  double residual;
};

NormalEquations linearise(const FilterState& x, const std::vector<RegistrationPoint>& points,
                          const VoxelMap& map, const std::vector<uint8_t>& use,
                          std::vector<uint8_t>& matched, std::vector<PointTerm>& terms) {
  terms.resize(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t i = range.begin(); i < range.end(); ++i) {
                        matched[i] = 0;
                        if (!use[i]) continue;
                        PointWithCov q;
                        q.point = x.rotation * points[i].body + x.position;
                        q.cov = x.rotation * points[i].body_cov * x.rotation.transpose();
                        const auto m = map.match(q);
                        if (!m) continue;
                        matched[i] = 1;
                        const Eigen::Vector3d& n = m->plane.normal;
                        PointTerm& t = terms[i];
                        t.h.head<3>() =
                            -(n.transpose() * x.rotation * skew(points[i].body)).transpose();
                        t.h.tail<3>() = n;
                        t.weight = 1.0 / (m->sigma * m->sigma);
                        t.residual = m->distance;
                      }
                    });
  NormalEquations ne;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!matched[i]) continue;
    const PointTerm& t = terms[i];
    ne.HtWH.noalias() += t.weight * t.h * t.h.transpose();
    ne.HtWr.noalias() += t.weight * t.h * t.residual;
    ++ne.count;
  }
  return ne;
}

// Smallest eigenvalue and condition number (largest / smallest) of an information block.
void conditioning(const Eigen::Matrix3d& m, double* smallest, double* condition) {
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m, Eigen::EigenvaluesOnly).eigenvalues();
  *smallest = ev(0);
  *condition = ev(0) > 0 ? ev(2) / ev(0) : std::numeric_limits<double>::infinity();
}

}  // namespace

IekfResult iekfUpdate(FilterState& state, const std::vector<RegistrationPoint>& points,
                      const VoxelMap& map, const IekfOptions& options,
                      const PointSelector& selector) {
  IekfResult result;
  const FilterState prior = state;
  const Matrix18d prior_info = prior.cov.inverse();
  FilterState x = prior;
  std::vector<uint8_t> use(points.size(), 1);
  std::vector<PointTerm> terms;
  result.matched_mask.assign(points.size(), 0);
  Matrix18d A = prior_info;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (selector) {
      std::fill(use.begin(), use.end(), 1);
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = x.rotation;
      pose.translation() = x.position;
      selector(it, pose, use);
    }
    const NormalEquations ne = linearise(x, points, map, use, result.matched_mask, terms);
    result.iterations = it + 1;
    result.matched = ne.count;
    if (ne.count < options.min_matches) {
      state = prior;
      return result;
    }
    // Gauss-Newton step on  |x [-] prior|^2_{P^-1} + sum r^2 / sigma^2  around the iterate.
    A = prior_info;
    A.topLeftCorner<6, 6>() += ne.HtWH;
    Vector18d b = -prior_info * x.minus(prior);
    b.head<6>() -= ne.HtWr;
    addVehiclePrior(x, options.gyro, options.vehicle, A, b);
    const Vector18d delta = A.ldlt().solve(b);
    x = x.plus(delta);
    conditioning(ne.HtWH.topLeftCorner<3, 3>(), &result.degeneracy_rotation,
                 &result.condition_rotation);
    conditioning(ne.HtWH.bottomRightCorner<3, 3>(), &result.degeneracy_position,
                 &result.condition_position);
    if (delta.segment<3>(err::kRot).norm() < options.convergence_rotation &&
        delta.segment<3>(err::kPos).norm() < options.convergence_translation)
      break;
  }
  result.updated = true;
  x.cov = A.inverse();
  x.cov = 0.5 * (x.cov + x.cov.transpose());
  state = x;
  return result;
}

}  // namespace stlio
