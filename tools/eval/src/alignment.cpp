#include "stlio/eval/alignment.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <stdexcept>

namespace stlio::eval {
namespace {

// Rank of the cross-covariance below 2, relative to its largest singular value.
bool degenerateCovariance(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  const Eigen::Matrix3Xd ac = a.colwise() - a.rowwise().mean();
  const Eigen::Matrix3Xd bc = b.colwise() - b.rowwise().mean();
  const Eigen::Matrix3d cov = bc * ac.transpose() / static_cast<double>(a.cols());
  const Eigen::Vector3d d = Eigen::JacobiSVD<Eigen::Matrix3d>(cov).singularValues();
  return !(d(0) > 0.0) || d(1) <= 1e-12 * d(0);
}

}  // namespace

RigidAlignment alignRigid(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& dst) {
  if (src.size() != dst.size() || src.empty()) {
    throw std::invalid_argument("alignRigid needs two equally long, non-empty point lists");
  }
  const auto n = static_cast<Eigen::Index>(src.size());
  Eigen::Matrix3Xd a(3, n);
  Eigen::Matrix3Xd b(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    a.col(i) = src[static_cast<size_t>(i)];
    b.col(i) = dst[static_cast<size_t>(i)];
  }
  RigidAlignment result;
  // Eigen's implementation of Umeyama's method; without scaling it is the SE(3) fit evo uses
  // (same reflection rule: S = diag(1, 1, -1) when det U det V < 0).
  result.transform.matrix() = Eigen::umeyama(a, b, false);
  result.degenerate = degenerateCovariance(a, b);
  return result;
}

}  // namespace stlio::eval
