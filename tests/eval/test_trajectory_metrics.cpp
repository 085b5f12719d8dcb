// ATE after SE(3) alignment (what `evo_ape tum gt est --align` prints), path length and drift.
#include <catch2/catch.hpp>
#include <cmath>

#include "make_pose.hpp"

#include "stlio/eval/trajectory_metrics.hpp"

namespace {

using stlio::eval::Pose;
using stlio::eval::Trajectory;

using stlio::eval::test::makePose;

Pose transformed(const Eigen::Isometry3d& t, const Pose& p) {
  return makePose(p.time, t * p.position, Eigen::Quaterniond(t.linear() * p.orientation));
}

Eigen::Isometry3d arbitraryTransform() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(1.9, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(12.5, -7.25, 3.0);
  return t;
}

// The unit square with z offsets +a, -a, +a, -a on the estimate.
//
// By hand: both centroids are (0.5, 0.5, 0). Centred, the ground truth is (-+.5, -+.5, 0) and the
// estimate the same with z = +-a. The cross-covariance (1/4) sum gt_c est_c^T is diag(1/4, 1/4, 0):
// its x-z and y-z terms cancel, (-.5)(a) + (.5)(-a) + (.5)(a) + (-.5)(-a) = 0, because the offsets
// follow z = 4 a x y (a saddle), which no rotation or translation can take up. Umeyama therefore
// gives R = I, t = 0, every error is exactly a, so RMSE = mean = median = max = a.
void unitSquareWithSaddle(double a, Trajectory* gt, Trajectory* est) {
  const Eigen::Vector3d corners[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const double offsets[4] = {a, -a, a, -a};
  for (int k = 0; k < 4; ++k) {
    gt->push_back(makePose(0.1 * k, corners[k]));
    est->push_back(makePose(0.1 * k, corners[k] + Eigen::Vector3d(0, 0, offsets[k])));
  }
}

}  // namespace

TEST_CASE("a rigidly transformed copy has zero ATE, drift and RPE") {
  Trajectory gt;
  Trajectory est;
  const Eigen::Isometry3d t = arbitraryTransform();
  for (int k = 0; k < 200; ++k) {
    const double s = 0.05 * k;  // a helix, 1 m radius, with turning orientation
    const Eigen::Quaterniond q(Eigen::AngleAxisd(s, Eigen::Vector3d::UnitZ()));
    const Pose p = makePose(100.0 + 0.1 * k, {std::cos(s), std::sin(s), 0.2 * s}, q);
    gt.push_back(p);
    est.push_back(transformed(t, p));
  }
  stlio::eval::TrajectoryOptions options;
  options.rpe_distance = 2.0;
  const auto m = stlio::eval::evaluateTrajectory(gt, est, options);
  CHECK(m.matched == 200);
  CHECK(m.unmatched_gt == 0);
  CHECK(m.unmatched_est == 0);
  CHECK(m.ate.rmse < 1e-9);
  CHECK(m.ate.max < 1e-9);
  CHECK(m.end_drift < 1e-9);
  CHECK(m.rpe.segments > 100);
  CHECK(m.rpe.translation_percent.max < 1e-7);
  CHECK(m.rpe.rotation_deg_per_m.max < 1e-6);
  CHECK((m.alignment.matrix() - t.inverse().matrix()).norm() < 1e-9);
}

TEST_CASE("z offsets alternating on a unit square give ATE = a exactly") {
  const double a = 0.3;
  Trajectory gt;
  Trajectory est;
  unitSquareWithSaddle(a, &gt, &est);
  const auto m = stlio::eval::evaluateTrajectory(gt, est, {});
  CHECK(m.ate.rmse == Approx(a).epsilon(1e-12));
  CHECK(m.ate.mean == Approx(a).epsilon(1e-12));
  CHECK(m.ate.median == Approx(a).epsilon(1e-12));
  CHECK(m.ate.max == Approx(a).epsilon(1e-12));
  CHECK(m.ate.std_dev == Approx(0.0).margin(1e-12));
  CHECK((m.alignment.matrix() - Eigen::Matrix4d::Identity()).norm() < 1e-12);
  CHECK_FALSE(m.alignment_degenerate);  // rank 2: a plane is enough
  CHECK(m.path_length == Approx(3.0));
  CHECK(m.ate_percent == Approx(10.0));
  // First poses aligned (identity orientation, +a vs 0): the last estimate sits at z = -a - a.
  CHECK(m.end_drift == Approx(2 * a));
}

TEST_CASE("a non-trivial alignment is found and undone") {
  // The same saddle, then the whole estimate moved by an arbitrary rigid transform T: Umeyama must
  // return T^-1 and the errors stay exactly a (the alignment is rigid, distances are kept).
  const double a = 0.25;
  Trajectory gt;
  Trajectory est;
  unitSquareWithSaddle(a, &gt, &est);
  const Eigen::Isometry3d t = arbitraryTransform();
  for (Pose& p : est) p = transformed(t, p);
  const auto m = stlio::eval::evaluateTrajectory(gt, est, {});
  CHECK(m.ate.rmse == Approx(a).epsilon(1e-9));
  CHECK(m.ate.max == Approx(a).epsilon(1e-9));
  CHECK((m.alignment.matrix() - t.inverse().matrix()).norm() < 1e-9);
}

TEST_CASE("unmatched poses are counted and kept out of the alignment") {
  // The transformed saddle again, plus estimated poses 50 ms away from any ground truth that lie
  // far off: they must not be matched, so they cannot spoil the fit.
  const double a = 0.2;
  Trajectory gt;
  Trajectory est;
  unitSquareWithSaddle(a, &gt, &est);
  const Eigen::Isometry3d t = arbitraryTransform();
  Trajectory est_with_extra;
  for (const Pose& p : est) {
    est_with_extra.push_back(transformed(t, p));
    est_with_extra.push_back(makePose(p.time + 0.05, {100.0, 100.0, 100.0}));
  }
  const auto m = stlio::eval::evaluateTrajectory(gt, est_with_extra, {});
  CHECK(m.matched == 4);
  CHECK(m.unmatched_est == 4);
  CHECK(m.unmatched_gt == 0);
  CHECK(m.ate.rmse == Approx(a).epsilon(1e-9));
}

TEST_CASE("scale drift shows as end drift in percent of the path") {
  Trajectory gt;
  Trajectory est;
  for (int k = 0; k <= 50; ++k) {
    gt.push_back(makePose(0.1 * k, {1.0 * k, 0, 0}));
    est.push_back(makePose(0.1 * k, {1.03 * k, 0, 0}));
  }
  const auto m = stlio::eval::evaluateTrajectory(gt, est, {});
  CHECK(m.path_length == Approx(50.0));
  CHECK(m.end_drift == Approx(1.5));
  CHECK(m.end_drift_percent == Approx(3.0));
  CHECK(m.alignment_degenerate);  // a straight line: rotation about it undetermined
  CHECK(m.ate.rmse < 0.5);        // still the least-squares residual of the scaled line
}

TEST_CASE("fewer than 3 matched poses is an error naming files and time ranges") {
  Trajectory gt;
  Trajectory est;
  for (int k = 0; k < 10; ++k) {
    gt.push_back(makePose(1.7e9 + 0.1 * k, {1.0 * k, 0, 0}));
    est.push_back(makePose(0.1 * k, {1.0 * k, 0, 0}));  // relative time base: no match
  }
  stlio::eval::TrajectoryOptions options;
  options.gt_name = "sim/gt.tum";
  options.est_name = "run/trajectory.tum";
  try {
    stlio::eval::evaluateTrajectory(gt, est, options);
    FAIL("no error");
  } catch (const stlio::eval::TrajectoryError& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("sim/gt.tum"));
    CHECK_THAT(what, Catch::Contains("run/trajectory.tum"));
    CHECK_THAT(what, Catch::Contains("t = 0.000000 .. 0.900000 s"));
    CHECK_THAT(what, Catch::Contains("t = 1700000000.000000 .. 1700000000.900000 s"));
    CHECK_THAT(what, Catch::Contains("only 0 pose(s)"));
  }
}
