#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

#include "stlio/core/point_noise.hpp"
#include "stlio/core/voxel_map.hpp"

using namespace stlio;

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Two unit vectors spanning the plane orthogonal to n.
Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  Eigen::Matrix<double, 3, 2> t;
  t << t1, n.cross(t1).normalized();
  return t;
}

// A side x side grid over a width x height patch of the plane (center, normal), noise-free.
std::vector<Eigen::Vector3d> grid(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                                  double width, double height, int side) {
  const Eigen::Matrix<double, 3, 2> t = tangentBasis(normal);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double u = (i / (side - 1.0) - 0.5) * width, v = (j / (side - 1.0) - 0.5) * height;
      out.push_back(center + u * t.col(0) + v * t.col(1));
    }
  }
  return out;
}

// Each true point displaced by a draw from its own covariance.
std::vector<PointWithCov> noisy(const std::vector<Eigen::Vector3d>& truth,
                                const std::vector<Eigen::Matrix3d>& covs, std::mt19937& rng) {
  std::normal_distribution<double> gauss;
  std::vector<PointWithCov> out(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Matrix3d l = covs[i].llt().matrixL();
    out[i].point = truth[i] + l * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    out[i].cov = covs[i];
  }
  return out;
}

// VoxelMap's init_plane, literally: per-point Jacobians of the smallest eigenvector (through the
// other eigenvectors and the eigenvalue gaps) and of the centroid (I / N). The oracle for the
// moment-based implementation.
Plane literalVoxelMapFit(const std::vector<PointWithCov>& points) {
  const double n = static_cast<double>(points.size());
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const PointWithCov& p : points) {
    center += p.point;
    scatter += p.point * p.point.transpose();
  }
  center /= n;
  scatter = scatter / n - center * center.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);  // iterative, ascending
  const Eigen::Vector3d lambda = eig.eigenvalues();
  const Eigen::Matrix3d u = eig.eigenvectors();
  Plane plane;
  for (const PointWithCov& p : points) {
    Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
    for (int m = 1; m < 3; ++m) {
      f.row(m) = (p.point - center).transpose() / (n * (lambda(0) - lambda(m))) *
                 (u.col(m) * u.col(0).transpose() + u.col(0) * u.col(m).transpose());
    }
    Eigen::Matrix<double, 6, 3> j;
    j.topRows<3>() = u * f;
    j.bottomRows<3>() = Eigen::Matrix3d::Identity() / n;
    plane.cov += j * p.cov * j.transpose();
  }
  plane.center = center;
  plane.normal = u.col(0);
  plane.min_eigenvalue = lambda(0);
  return plane;
}

}  // namespace

TEST_CASE("fitPlane recovers a known plane, near the origin and far from it") {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.2, 0.93).normalized();
  const double sigma = 0.01;
  for (const Eigen::Vector3d& center :
       {Eigen::Vector3d(10, -5, 2), Eigen::Vector3d(1000, -2000, 50)}) {
    std::mt19937 rng(7);
    const std::vector<Eigen::Vector3d> truth = grid(center, normal, 2.0, 1.5, 15);
    const std::vector<Eigen::Matrix3d> covs(truth.size(),
                                            sigma * sigma * Eigen::Matrix3d::Identity());
    const std::optional<Plane> plane = fitPlane(noisy(truth, covs, rng), 0.01);
    REQUIRE(plane);
    CHECK(plane->points == 225);
    CHECK(plane->normal.norm() == Approx(1).epsilon(1e-12));
    // 225 points with 1 cm noise over 2 x 1.5 m: the normal is good to a few mrad.
    CHECK(std::abs(plane->normal.dot(normal)) > std::cos(0.005));
    CHECK((plane->center - center).norm() < 0.003);  // sigma / sqrt(225) = 0.7 mm per axis
    // The variance along the normal is the noise variance.
    CHECK(plane->min_eigenvalue == Approx(sigma * sigma).epsilon(0.25));
    // Largest spread: the 2 m side of a 15-point grid, std 0.617 m.
    CHECK(plane->radius == Approx(0.617).epsilon(0.02));
    // The predicted covariance is symmetric positive semi-definite.
    CHECK((plane->cov - plane->cov.transpose()).norm() < 1e-15);
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix6d>(plane->cov).eigenvalues().minCoeff() > -1e-15);
  }
}

TEST_CASE("fitPlane's covariance matches VoxelMap's per-point propagation") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const Eigen::Vector3d center(3, -1, 0.5);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.1, 0.7, -0.7).normalized();
  const Eigen::Matrix<double, 3, 2> t = tangentBasis(normal);
  std::vector<PointWithCov> points(40);
  for (PointWithCov& p : points) {
    p.point = center + 0.6 * uniform(rng) * t.col(0) + 0.3 * uniform(rng) * t.col(1) +
              0.02 * uniform(rng) * normal;
    // Arbitrary, different, anisotropic covariances.
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = 0.02 * uniform(rng);
    p.cov = a * a.transpose() + 1e-5 * Eigen::Matrix3d::Identity();
  }
  const std::optional<Plane> plane = fitPlane(points, 0.01);
  REQUIRE(plane);
  Plane expected = literalVoxelMapFit(points);
  if (expected.normal.dot(plane->normal) < 0) {  // eigenvector signs are arbitrary
    expected.normal = -expected.normal;
    expected.cov.topRightCorner<3, 3>() *= -1;
    expected.cov.bottomLeftCorner<3, 3>() *= -1;
  }
  CHECK((plane->normal - expected.normal).norm() < 1e-9);
  CHECK((plane->center - expected.center).norm() < 1e-12);
  CHECK(plane->min_eigenvalue == Approx(expected.min_eigenvalue).epsilon(1e-8));
  const auto relative = [](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return (a - b).norm() / b.norm();
  };
  CHECK(relative(plane->cov.topLeftCorner<3, 3>(), expected.cov.topLeftCorner<3, 3>()) < 1e-7);
  CHECK(relative(plane->cov.topRightCorner<3, 3>(), expected.cov.topRightCorner<3, 3>()) < 1e-7);
  CHECK(relative(plane->cov.bottomRightCorner<3, 3>(), expected.cov.bottomRightCorner<3, 3>()) <
        1e-12);
  // The cross term is not negligible here: the test would not see it missing otherwise.
  CHECK(expected.cov.topRightCorner<3, 3>().norm() >
        0.05 * std::sqrt(expected.cov.topLeftCorner<3, 3>().norm() *
                         expected.cov.bottomRightCorner<3, 3>().norm()));
}

TEST_CASE("fitPlane's covariance agrees with a Monte-Carlo estimate") {
  // A 1 x 1 m patch seen from a sensor at the origin, with range-bearing noise: the covariances
  // differ from point to point and are far from isotropic.
  const Eigen::Vector3d center(6, 2, -1);
  const Eigen::Vector3d normal = Eigen::Vector3d(-0.8, -0.2, 0.56).normalized();
  const std::vector<Eigen::Vector3d> truth = grid(center, normal, 1.0, 1.0, 7);
  std::vector<Eigen::Matrix3d> covs;
  for (const Eigen::Vector3d& p : truth) covs.push_back(rangeBearingCovariance(p, 0.03, 0.003));

  // Errors in 5 dimensions: the normal's two tangent components, the centre's three.
  const Eigen::Matrix<double, 3, 2> t = tangentBasis(normal);
  Eigen::Matrix<double, 5, 6> project = Eigen::Matrix<double, 5, 6>::Zero();
  project.topLeftCorner<2, 3>() = t.transpose();
  project.bottomRightCorner<3, 3>().setIdentity();

  constexpr int kTrials = 500;
  std::mt19937 rng(2024);
  std::vector<Eigen::Matrix<double, 5, 1>> errors;
  Eigen::Matrix<double, 5, 5> predicted = Eigen::Matrix<double, 5, 5>::Zero();
  for (int k = 0; k < kTrials; ++k) {
    std::optional<Plane> plane = fitPlane(noisy(truth, covs, rng), 0.01);
    REQUIRE(plane);
    Matrix6d cov = plane->cov;
    if (plane->normal.dot(normal) < 0) {  // align the sign with the truth, the cross term too
      plane->normal = -plane->normal;
      cov.topRightCorner<3, 3>() *= -1;
      cov.bottomLeftCorner<3, 3>() *= -1;
    }
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = plane->normal - normal;
    e.tail<3>() = plane->center - center;
    errors.push_back(project * e);
    predicted += project * cov * project.transpose() / kTrials;
  }
  Eigen::Matrix<double, 5, 1> mean = Eigen::Matrix<double, 5, 1>::Zero();
  for (const auto& e : errors) mean += e / kTrials;
  Eigen::Matrix<double, 5, 5> empirical = Eigen::Matrix<double, 5, 5>::Zero();
  for (const auto& e : errors) empirical += (e - mean) * (e - mean).transpose() / (kTrials - 1);

  // Each variance within 30 %.
  for (int i = 0; i < 5; ++i) {
    INFO("component " << i << ": empirical " << empirical(i, i) << ", predicted "
                      << predicted(i, i));
    CHECK(empirical(i, i) / predicted(i, i) == Approx(1).margin(0.3));
  }
  // And in every direction, correlations included: whitened by the prediction, the empirical
  // covariance has all its eigenvalues within 30 % of 1.
  const Eigen::Matrix<double, 5, 5> w =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>>(predicted).operatorInverseSqrt();
  const Eigen::Matrix<double, 5, 1> whitened =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>>(w * empirical * w).eigenvalues();
  INFO("whitened eigenvalues " << whitened.transpose());
  CHECK(whitened.minCoeff() > 0.7);
  CHECK(whitened.maxCoeff() < 1.3);
  // The normal is unbiased to first order: its mean error is small against its spread.
  CHECK(std::abs(mean(0)) < 0.2 * std::sqrt(predicted(0, 0)));
  CHECK(std::abs(mean(1)) < 0.2 * std::sqrt(predicted(1, 1)));
}

TEST_CASE("fitPlane rejects non-planar scatter") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<PointWithCov> corner, sphere, rough;
  const Eigen::Matrix3d cov = 1e-4 * Eigen::Matrix3d::Identity();
  for (int i = 0; i < 200; ++i) {
    // A floor and a wall meeting along the y axis: smallest eigenvalue ~0.04 m^2.
    const double a = uniform(rng), b = uniform(rng);
    corner.push_back({i % 2 ? Eigen::Vector3d(a, b, 0) : Eigen::Vector3d(0, b, a), cov});
    sphere.push_back(
        {0.5 * Eigen::Vector3d(uniform(rng) - 0.5, uniform(rng) - 0.5, uniform(rng) - 0.5)
                   .normalized(),
         cov});
    // A plane with 20 cm noise: too rough for 0.01 m^2.
    rough.push_back({Eigen::Vector3d(a, b, 0.2 * std::sqrt(3.0) * (2 * uniform(rng) - 1)), cov});
  }
  CHECK_FALSE(fitPlane(corner, 0.01));
  CHECK_FALSE(fitPlane(sphere, 0.01));
  CHECK_FALSE(fitPlane(rough, 0.01));
  // The threshold is what decides: a generous one accepts the rough plane.
  CHECK(fitPlane(rough, 0.1));
}

TEST_CASE("fitPlane: too few, coincident, collinear and non-finite points give no plane") {
  const Eigen::Matrix3d cov = 1e-4 * Eigen::Matrix3d::Identity();
  CHECK_FALSE(fitPlane({}, 0.01));
  CHECK_FALSE(fitPlane({{Eigen::Vector3d(1, 2, 3), cov}, {Eigen::Vector3d(2, 2, 3), cov}}, 0.01));
  std::vector<PointWithCov> same(10, {Eigen::Vector3d(5, -3, 1), cov});
  CHECK_FALSE(fitPlane(same, 0.01));
  std::vector<PointWithCov> line;
  for (int i = 0; i < 10; ++i)
    line.push_back({Eigen::Vector3d(1, 2, 3) + i * Eigen::Vector3d(0.1, 0.05, 0), cov});
  CHECK_FALSE(fitPlane(line, 0.01));
  std::vector<PointWithCov> square = {{Eigen::Vector3d(0, 0, 1), cov},
                                      {Eigen::Vector3d(1, 0, 1), cov},
                                      {Eigen::Vector3d(0, 1, 1), cov},
                                      {Eigen::Vector3d(1, 1, 1), cov}};
  // Noise-free coplanar points are a plane (smallest eigenvalue 0, finite covariance).
  const std::optional<Plane> exact = fitPlane(square, 0.01);
  REQUIRE(exact);
  CHECK(exact->normal.isApprox(Eigen::Vector3d::UnitZ()));  // the sign is canonical: largest > 0
  CHECK(exact->cov.allFinite());
  square[2].point.x() = std::nan("");
  CHECK_FALSE(fitPlane(square, 0.01));
}

TEST_CASE("fitPlane is deterministic for a given point order") {
  std::mt19937 rng(5);
  const std::vector<Eigen::Vector3d> truth =
      grid(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0.6, 0.8), 1, 1, 6);
  const std::vector<Eigen::Matrix3d> covs(truth.size(), 4e-4 * Eigen::Matrix3d::Identity());
  const std::vector<PointWithCov> points = noisy(truth, covs, rng);
  const std::optional<Plane> a = fitPlane(points, 0.01), b = fitPlane(points, 0.01);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->normal == b->normal);
  CHECK(a->center == b->center);
  CHECK(a->cov == b->cov);
  CHECK(a->min_eigenvalue == b->min_eigenvalue);
}
