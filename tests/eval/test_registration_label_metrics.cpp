// Registration-level label figures: supported recall, false exclusion, UNRELIABLE shares.
#include <catch2/catch.hpp>
#include <cmath>

#include "stlio/eval/label_metrics.hpp"

namespace {

// gt: 0 static, 1 dynamic, 3 no return.  output: 0 STATIC 1 DYNAMIC 2 UNRELIABLE 3 FILTERED
constexpr uint8_t S = 0, D = 1, U = 2, F = 3;

}  // namespace

TEST_CASE("registration-level figures count only the evaluated points") {
  stlio::eval::LabelAccumulator acc;
  // GT static, evaluated 5: STATIC x2, DYNAMIC x1, UNRELIABLE x2 (one more FILTERED by output).
  // GT dynamic, evaluated 6: DYNAMIC x3, STATIC x1, UNRELIABLE x2 (one more FILTERED by output).
  // GT no return: whatever the output says, excluded.
  const std::vector<uint8_t> gt = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 3, 3, 3};
  const std::vector<uint8_t> out = {S, S, D, U, U, F, D, D, D, S, U, U, F, D, U, S};
  acc.addScan("t=1", gt, out, {});
  const auto m = acc.result();
  REQUIRE(m.gt_static == 5);
  REQUIRE(m.gt_dynamic == 6);
  CHECK(m.supported_recall == Approx(3.0 / 4.0));  // DYNAMIC / (STATIC + DYNAMIC)
  CHECK(m.false_exclusion == Approx(1.0 / 5.0));
  CHECK(m.unreliable_share_static == Approx(2.0 / 5.0));
  CHECK(m.unreliable_share_dynamic == Approx(2.0 / 6.0));
  // The point-wise figures are unchanged by the new ones: UNRELIABLE kept for SA, missed for DA.
  CHECK(m.sa == Approx(4.0 / 5.0));
  CHECK(m.da == Approx(3.0 / 6.0));
}

TEST_CASE("registration-level figures add up over scans") {
  stlio::eval::LabelAccumulator acc;
  acc.addScan("a", {0, 0, 1, 1}, {S, D, D, U}, {});
  acc.addScan("b", {0, 0, 1, 1}, {S, S, S, S}, {});
  const auto m = acc.result();
  CHECK(m.supported_recall == Approx(1.0 / 3.0));
  CHECK(m.false_exclusion == Approx(1.0 / 4.0));
  CHECK(m.unreliable_share_static == Approx(0.0));
  CHECK(m.unreliable_share_dynamic == Approx(1.0 / 4.0));
}

TEST_CASE("registration-level figures are NaN when their denominator is empty") {
  SECTION("every GT-dynamic point UNRELIABLE: no supported point, recall undefined") {
    stlio::eval::LabelAccumulator acc;
    acc.addScan("a", {0, 1, 1}, {S, U, U}, {});
    const auto m = acc.result();
    CHECK(std::isnan(m.supported_recall));
    CHECK(m.unreliable_share_dynamic == Approx(1.0));
    CHECK(m.false_exclusion == Approx(0.0));
    CHECK(m.unreliable_share_static == Approx(0.0));
  }
  SECTION("no evaluated GT-static point") {
    stlio::eval::LabelAccumulator acc;
    acc.addScan("a", {0, 1, 3}, {F, D, S}, {});
    const auto m = acc.result();
    CHECK(std::isnan(m.false_exclusion));
    CHECK(std::isnan(m.unreliable_share_static));
    CHECK(m.supported_recall == Approx(1.0));
    CHECK(m.unreliable_share_dynamic == Approx(0.0));
  }
  SECTION("no GT-dynamic point at all") {
    stlio::eval::LabelAccumulator acc;
    acc.addScan("a", {0, 0}, {S, D}, {});
    const auto m = acc.result();
    CHECK(std::isnan(m.supported_recall));
    CHECK(std::isnan(m.unreliable_share_dynamic));
    CHECK(m.false_exclusion == Approx(0.5));
  }
  SECTION("nothing at all") {
    const auto m = stlio::eval::LabelAccumulator().result();
    CHECK(std::isnan(m.supported_recall));
    CHECK(std::isnan(m.false_exclusion));
    CHECK(std::isnan(m.unreliable_share_static));
    CHECK(std::isnan(m.unreliable_share_dynamic));
  }
}
