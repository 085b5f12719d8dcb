// The plot's top-view window: one scale on both axes, never a thin strip.
#include <catch2/catch.hpp>
#include <limits>

#include "stlio/eval/plot_window.hpp"

using stlio::eval::topViewWindow;
using stlio::eval::TopViewWindow;

namespace {

double width(const TopViewWindow& w) { return w.x_max - w.x_min; }
double height(const TopViewWindow& w) { return w.y_max - w.y_min; }

}  // namespace

TEST_CASE("a nearly straight run gets a square window around its centre") {
  // 25 m along x, 1 m wide: the case that became a strip under its legend.
  const std::vector<Eigen::Vector3d> gt = {{0, -0.5, 0}, {12, 0.5, 0}, {25, 0, 0}};
  const std::vector<Eigen::Vector3d> est = {{0.2, -0.4, 3}, {24.8, 0.1, -3}};
  const TopViewWindow w = topViewWindow(gt, est);
  CHECK(width(w) == Approx(25.0 * 1.1));
  CHECK(height(w) == Approx(width(w)));
  CHECK(0.5 * (w.x_min + w.x_max) == Approx(12.5));
  CHECK(0.5 * (w.y_min + w.y_max) == Approx(0.0).margin(1e-12));
}

TEST_CASE("the window holds both paths, the longer span sets its side") {
  // A 30 m x 20 m loop along y, the estimate reaching further than the ground truth.
  const std::vector<Eigen::Vector3d> gt = {{-10, -15, 0}, {10, 15, 0}};
  const std::vector<Eigen::Vector3d> est = {{0, 16, 0}};
  const TopViewWindow w = topViewWindow(gt, est);
  CHECK(height(w) == Approx(31.0 * 1.1));
  CHECK(width(w) == Approx(height(w)));
  CHECK(w.y_min < -15.0);
  CHECK(w.y_max > 16.0);
  CHECK(w.x_min < -10.0);
  CHECK(w.x_max > 10.0);
}

TEST_CASE("standing still, no positions or non-finite ones still give a window") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TopViewWindow still = topViewWindow({{3, 4, 0}, {3, 4, 0}}, {{nan, 100, 0}});
  CHECK(width(still) == Approx(1.1));
  CHECK(height(still) == Approx(1.1));
  CHECK(0.5 * (still.x_min + still.x_max) == Approx(3.0));
  CHECK(0.5 * (still.y_min + still.y_max) == Approx(4.0));
  const TopViewWindow none = topViewWindow({}, {});
  CHECK(width(none) == Approx(1.1));
  CHECK(none.x_min == Approx(-0.55));
}
