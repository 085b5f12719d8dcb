#include "stlio/eval/plot_window.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stlio::eval {
namespace {

struct Bounds {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
  double span() const { return empty() ? 0.0 : hi - lo; }
  double centre() const { return empty() ? 0.0 : 0.5 * (lo + hi); }
};

}  // namespace

TopViewWindow topViewWindow(const std::vector<Eigen::Vector3d>& a,
                            const std::vector<Eigen::Vector3d>& b) {
  Bounds x;
  Bounds y;
  for (const std::vector<Eigen::Vector3d>* path : {&a, &b}) {
    for (const Eigen::Vector3d& p : *path) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      x.add(p.x());
      y.add(p.y());
    }
  }
  const double side =
      (1.0 + 2.0 * kTopViewMargin) * std::max({x.span(), y.span(), kTopViewMinExtent});
  return {x.centre() - 0.5 * side, x.centre() + 0.5 * side, y.centre() - 0.5 * side,
          y.centre() + 0.5 * side};
}

}  // namespace stlio::eval
