// Point-wise SA / DA / HA over labels.
#include <catch2/catch.hpp>

#include "stlio/eval/label_metrics.hpp"

TEST_CASE("SA, DA and HA count points, FILTERED on either side excluded") {
  stlio::eval::LabelAccumulator acc;
  // gt:  0 static, 1 dynamic, 3 no return.  output: 0 STATIC 1 DYNAMIC 2 UNRELIABLE 3 FILTERED
  // static points: 4 evaluated (outputs 0, 0, 2, 1) -> 3 kept; one static point FILTERED by output
  // dynamic points: 4 evaluated (1, 1, 1, 2) -> 3 caught; one dynamic no-return in GT
  const std::vector<uint8_t> gt = {0, 0, 0, 0, 0, 1, 1, 1, 1, 3, 3};
  const std::vector<uint8_t> out = {0, 0, 2, 1, 3, 1, 1, 1, 2, 0, 3};
  const std::vector<uint16_t> ids = {0, 0, 0, 0, 0, 7, 7, 9, 9, 0, 0};
  acc.addScan("t=1", gt, out, ids);
  const auto m = acc.result();
  CHECK(m.scans == 1);
  CHECK(m.points == 11);
  CHECK(m.excluded == 3);
  CHECK(m.evaluated == 8);
  CHECK(m.gt_static == 4);
  CHECK(m.static_kept == 3);
  CHECK(m.gt_dynamic == 4);
  CHECK(m.dynamic_caught == 3);
  CHECK(m.sa == Approx(0.75));
  CHECK(m.da == Approx(0.75));
  CHECK(m.ha == Approx(0.75));
  CHECK(m.unreliable == 2);
  CHECK(m.unreliable_share == Approx(0.25));
  CHECK(m.excluded_share == Approx(3.0 / 11.0));
  CHECK(m.gt_filtered == 2);
  CHECK(m.est_filtered == 2);
  CHECK(m.confusion[0][3] == 1);
  CHECK(m.confusion[2][0] == 1);
  REQUIRE(m.objects.size() == 2);
  CHECK(m.objects.at(7).points == 2);
  CHECK(m.objects.at(7).caught == 2);
  CHECK(m.objects.at(9).points == 2);
  CHECK(m.objects.at(9).caught == 1);
}

TEST_CASE("HA is the harmonic mean over several scans") {
  stlio::eval::LabelAccumulator acc;
  acc.addScan("a", {0, 0, 0, 0, 1}, {0, 0, 0, 1, 1}, {});  // SA 3/4, DA 1/1 so far
  acc.addScan("b", {1, 1, 1}, {0, 0, 1}, {});              // DA 2/4 in all
  const auto m = acc.result();
  CHECK(m.sa == Approx(0.75));
  CHECK(m.da == Approx(0.5));
  CHECK(m.ha == Approx(2 * 0.75 * 0.5 / 1.25));
  CHECK(m.objects.empty());
}

TEST_CASE("bad label input names the scan") {
  stlio::eval::LabelAccumulator acc;
  CHECK_THROWS_WITH(acc.addScan("t=5.0", {0, 0}, {0}, {}), Catch::Contains("t=5.0"));
  CHECK_THROWS_WITH(acc.addScan("t=6.0", {2}, {0}, {}), Catch::Contains("ground-truth label 2"));
  CHECK_THROWS_WITH(acc.addScan("t=7.0", {0}, {4}, {}), Catch::Contains("output label 4"));
  CHECK(acc.result().scans == 0);
}
