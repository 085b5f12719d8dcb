// Relative pose error per distance (KITTI style, see relative_error.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "make_pose.hpp"

#include "stlio/eval/relative_error.hpp"

namespace {

using stlio::eval::Pose;
using stlio::eval::Trajectory;

using stlio::eval::test::makePose;

}  // namespace

TEST_CASE("a 2 % scale drift gives 2 % translational RPE and no rotational RPE") {
  // Straight line, poses every metre: over any segment of length L the estimate moves 1.02 L, so
  // the relative-motion error is 0.02 L, i.e. 2 % of L.
  Trajectory gt;
  Trajectory est;
  for (int k = 0; k <= 40; ++k) {
    gt.push_back(makePose(0.1 * k, {1.0 * k, 0, 0}));
    est.push_back(makePose(0.1 * k, {1.02 * k, 0, 0}));
  }
  const auto rpe = stlio::eval::relativeError(gt, est, 10.0);
  CHECK(rpe.segments == 31);  // starts 0..30 have 10 m left
  CHECK(rpe.translation_percent.mean == Approx(2.0).epsilon(1e-9));
  CHECK(rpe.translation_percent.max == Approx(2.0).epsilon(1e-9));
  CHECK(rpe.rotation_deg_per_m.max == Approx(0.0).margin(1e-12));
}

TEST_CASE("a heading drift gives its rate in deg/m") {
  // Positions exact, heading drifting by 0.1 deg per metre: the rotational error of every 10 m
  // segment is 1 deg, i.e. 0.1 deg/m.
  Trajectory gt;
  Trajectory est;
  const double rate = 0.1 * 3.14159265358979323846 / 180.0;
  for (int k = 0; k <= 30; ++k) {
    gt.push_back(makePose(0.1 * k, {0.5 * k, 0, 0}));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rate * 0.5 * k, Eigen::Vector3d::UnitZ()));
    est.push_back(makePose(0.1 * k, {0.5 * k, 0, 0}, q));
  }
  const auto rpe = stlio::eval::relativeError(gt, est, 10.0);
  CHECK(rpe.segments == 11);
  CHECK(rpe.rotation_deg_per_m.mean == Approx(0.1).epsilon(1e-9));
}

TEST_CASE("a path shorter than the RPE distance has no segments") {
  Trajectory gt;
  for (int k = 0; k < 5; ++k) gt.push_back(makePose(k, {1.0 * k, 0, 0}));
  const auto rpe = stlio::eval::relativeError(gt, gt, 10.0);
  CHECK(rpe.segments == 0);
  CHECK(std::isnan(rpe.translation_percent.mean));
  CHECK_THROWS_AS(stlio::eval::relativeError(gt, gt, 0.0), std::invalid_argument);
}
