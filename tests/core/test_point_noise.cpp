#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "stlio/core/point_noise.hpp"

using namespace stlio;

TEST_CASE("range-bearing covariance: range variance along the beam, r * bearing across it") {
  const Eigen::Vector3d p(3, 4, 12);  // range 13 m
  const double range_sigma = 0.03, bearing_sigma = 0.002;
  const Eigen::Matrix3d cov = rangeBearingCovariance(p, range_sigma, bearing_sigma);
  CHECK((cov - cov.transpose()).norm() == 0);

  const double across = std::pow(13 * bearing_sigma, 2);  // 6.76e-4 m^2, below 9e-4 along it
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending: across, across, range
  CHECK(lambda(0) == Approx(across).epsilon(1e-9));
  CHECK(lambda(1) == Approx(across).epsilon(1e-9));
  CHECK(lambda(2) == Approx(range_sigma * range_sigma).epsilon(1e-9));
  // The range eigenvector is the beam; any orthogonal direction gets the bearing variance.
  CHECK(std::abs(eig.eigenvectors().col(2).dot(p.normalized())) == Approx(1).epsilon(1e-12));
  const Eigen::Vector3d beam = p.normalized();
  CHECK((cov * beam - range_sigma * range_sigma * beam).norm() < 1e-15);
  const Eigen::Vector3d side = p.cross(Eigen::Vector3d::UnitX()).normalized();
  CHECK((cov * side - across * side).norm() < 1e-15);
}

TEST_CASE("range-bearing covariance: the across-beam variance grows with the square of range") {
  const Eigen::Vector3d dir = Eigen::Vector3d(1, -2, 0.5).normalized();
  const Eigen::Vector3d side = dir.cross(Eigen::Vector3d::UnitZ()).normalized();
  const double at10 = side.dot(rangeBearingCovariance(10 * dir, 0.02, 0.001) * side);
  const double at40 = side.dot(rangeBearingCovariance(40 * dir, 0.02, 0.001) * side);
  CHECK(at40 == Approx(16 * at10).epsilon(1e-12));
  // Along the beam, range does not matter.
  CHECK(dir.dot(rangeBearingCovariance(40 * dir, 0.02, 0.001) * dir) == Approx(4e-4));
}

TEST_CASE("range-bearing covariance at the origin is finite and isotropic") {
  for (const Eigen::Vector3d& p : {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(1e-300, 0, 0),
                                   Eigen::Vector3d(0, -1e-12, 1e-12)}) {
    const Eigen::Matrix3d cov = rangeBearingCovariance(p, 0.02, 0.01);
    REQUIRE(cov.allFinite());
    CHECK((cov - 4e-4 * Eigen::Matrix3d::Identity()).norm() < 1e-18);
  }
  // Just above the cut-off the result is finite too (no division blow-up).
  CHECK(rangeBearingCovariance(Eigen::Vector3d(2e-9, 0, 0), 0.02, 0.01).allFinite());
}
