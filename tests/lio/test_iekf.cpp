#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "stlio/core/iekf_update.hpp"
#include "stlio/core/point_noise.hpp"
#include "stlio/sim/random.hpp"

using namespace stlio;

namespace {
// Points on a floor and three walls of a 20 m room, world frame.
std::vector<Eigen::Vector3d> roomPoints(uint64_t seed, int per_plane) {
  const sim::CounterRng rng(seed, 1);
  std::vector<Eigen::Vector3d> out;
  uint64_t k = 0;
  for (int i = 0; i < per_plane; ++i) {
    const double u = rng.uniform(k++) * 20 - 10, v = rng.uniform(k++) * 20 - 10;
    const double h = rng.uniform(k++) * 4;
    out.emplace_back(u, v, 0.0);          // floor
    out.emplace_back(10.0, u, h);         // wall x = 10
    out.emplace_back(u, 10.0, h);         // wall y = 10
    out.emplace_back(-10.0, v, h);        // wall x = -10
    out.emplace_back(u * 0.3, -10.0, h);  // part of wall y = -10
  }
  return out;
}

Eigen::Matrix3d pointCov(const Eigen::Vector3d& p) {
  return rangeBearingCovariance(p, 0.02, 0.0017);
}
}  // namespace

TEST_CASE("one IEKF update recovers a known pose offset") {
  VoxelMapConfig map_config;
  VoxelMap map(map_config);
  std::vector<PointWithCov> map_points;
  for (const auto& p : roomPoints(1, 4000))
    map_points.push_back({p, Eigen::Matrix3d::Identity() * 1e-4});
  map.insert(map_points);
  REQUIRE(map.planeCount() > 50);

  // True body pose, and the scan seen from it.
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(1.0, -2.0, 1.5);
  std::vector<RegistrationPoint> scan;
  for (const auto& w : roomPoints(2, 600)) {
    RegistrationPoint rp;
    rp.body = truth.inverse() * w;
    rp.body_cov = pointCov(rp.body);
    scan.push_back(rp);
  }

  // Prior: off by 0.3 m and 2 degrees, with a covariance that admits it.
  FilterState prior;
  prior.rotation =
      truth.linear() *
      Eigen::AngleAxisd(0.035, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  prior.position = truth.translation() + Eigen::Vector3d(0.2, -0.15, 0.15);
  prior.cov = Matrix18d::Identity() * 1e-2;
  prior.cov.block<3, 3>(err::kPos, err::kPos) *= 10;

  IekfOptions options;
  options.max_iterations = 10;
  FilterState state = prior;
  const IekfResult r = iekfUpdate(state, scan, map, options);
  REQUIRE(r.updated);
  INFO("iterations " << r.iterations << ", matched " << r.matched);
  CHECK((state.position - truth.translation()).norm() < 0.01);
  CHECK(logSo3(state.rotation.transpose() * truth.linear()).norm() < 1e-3);
  CHECK(r.matched > 1500);
  // The update shrinks the pose covariance and reports a well-constrained problem.
  CHECK(state.cov.block<3, 3>(err::kPos, err::kPos).trace() <
        prior.cov.block<3, 3>(err::kPos, err::kPos).trace() / 10);
  CHECK(r.degeneracy_position > 1e3);
}

TEST_CASE("a selector keeps points out of the residuals, and too few matches keep the prior") {
  VoxelMap map(VoxelMapConfig{});
  std::vector<PointWithCov> map_points;
  for (const auto& p : roomPoints(3, 2000))
    map_points.push_back({p, Eigen::Matrix3d::Identity() * 1e-4});
  map.insert(map_points);
  std::vector<RegistrationPoint> scan;
  for (const auto& w : roomPoints(4, 200)) scan.push_back({w, pointCov(w)});
  FilterState prior;
  prior.cov = Matrix18d::Identity() * 1e-2;
  int calls = 0;
  FilterState state = prior;
  const IekfResult r = iekfUpdate(state, scan, map, IekfOptions{},
                                  [&](int, const Eigen::Isometry3d&, std::vector<uint8_t>& use) {
                                    ++calls;
                                    for (size_t i = 0; i < use.size(); i += 2) use[i] = 0;
                                  });
  CHECK(calls == r.iterations);
  CHECK(r.matched <= 500);
  for (size_t i = 0; i < scan.size(); i += 2) CHECK(r.matched_mask[i] == 0);

  FilterState starved = prior;
  IekfOptions strict;
  strict.min_matches = 100000;
  const IekfResult none = iekfUpdate(starved, scan, map, strict);
  CHECK_FALSE(none.updated);
  CHECK(starved.position == prior.position);
  CHECK(starved.cov == prior.cov);
}
