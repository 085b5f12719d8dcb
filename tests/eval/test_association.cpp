// Association of poses by timestamp (evo's rule, see association.hpp).
#include <catch2/catch.hpp>

#include "stlio/eval/association.hpp"

namespace {

stlio::eval::Trajectory atTimes(const std::vector<double>& times) {
  stlio::eval::Trajectory poses;
  for (double t : times) {
    stlio::eval::Pose p;
    p.time = t;
    poses.push_back(p);
  }
  return poses;
}

}  // namespace

TEST_CASE("poses within 10 ms are paired, those beyond are not") {
  const auto gt = atTimes({0.0, 0.1, 0.2, 0.3, 0.4});
  const auto est = atTimes({0.0095, 0.1, 0.2105, 0.2899, 0.4101});  // dt 9.5, 0, 10.5, 10.1, 10.1
  const auto pairs = stlio::eval::associateByTime(gt, est, 0.01);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0].gt == 0);
  CHECK(pairs[0].est == 0);
  CHECK(pairs[1].gt == 1);
  CHECK(pairs[1].est == 1);
  // Same data with a wider tolerance: everything pairs.
  CHECK(stlio::eval::associateByTime(gt, est, 0.011).size() == 5);
}

TEST_CASE("the nearest pose is taken, and the denser trajectory is searched") {
  // Ground truth at 100 Hz, estimate at 10 Hz: each estimated pose finds its nearest gt pose.
  std::vector<double> gt_times;
  for (int k = 0; k < 100; ++k) gt_times.push_back(0.01 * k);
  const auto gt = atTimes(gt_times);
  const auto est = atTimes({0.002, 0.104, 0.5061});
  const auto pairs = stlio::eval::associateByTime(gt, est, 0.01);
  REQUIRE(pairs.size() == 3);
  CHECK(pairs[0].gt == 0);
  CHECK(pairs[1].gt == 10);
  CHECK(pairs[2].gt == 51);
  CHECK(pairs[2].est == 2);
  // Swapping the roles walks the shorter one again: the pairs are the same, mirrored.
  const auto mirrored = stlio::eval::associateByTime(est, gt, 0.01);
  REQUIRE(mirrored.size() == 3);
  CHECK(mirrored[1].gt == 1);
  CHECK(mirrored[1].est == 10);
}

TEST_CASE("association is one-to-one across a gap in the other trajectory") {
  const auto gt = atTimes({0.0, 1.0, 2.0});
  const auto est = atTimes({0.996, 1.003, 2.0});  // both first poses pick gt pose 1
  const auto pairs = stlio::eval::associateByTime(gt, est, 0.01);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0].gt == 1);
  CHECK(pairs[0].est == 1);  // the closer one (3 ms) wins over 4 ms
  CHECK(pairs[1].gt == 2);
}

TEST_CASE("unordered times are refused") {
  const auto gt = atTimes({0.0, 0.2, 0.1});
  const auto est = atTimes({0.0, 0.1, 0.2});
  CHECK_THROWS_AS(stlio::eval::associateByTime(gt, est, 0.01), std::invalid_argument);
}
