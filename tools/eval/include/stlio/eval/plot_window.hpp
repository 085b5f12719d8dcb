#pragma once
// The x-y window of the plot's top view: a square around the data's centre. Both axes keep one
// scale, so that the trajectory's shape is drawn true. Left to gnuplot (`set size ratio -1` with
// autoscaled ranges), a nearly straight run (25 m long, 1 m wide) became a strip a few pixels high
// under its own legend; in a square window the panel fills its half of the image whatever the
// path's shape, at the same scale, and the legend above it stays next to it.
#include <Eigen/Core>
#include <vector>

namespace stlio::eval {

inline constexpr double kTopViewMargin = 0.05;    // of the side, on either end of the longer span
inline constexpr double kTopViewMinExtent = 1.0;  // m: a robot standing still still gets a window

struct TopViewWindow {
  double x_min = 0.0, x_max = 0.0;
  double y_min = 0.0, y_max = 0.0;
};

// The window holding the finite x-y positions of both paths (z is ignored).
TopViewWindow topViewWindow(const std::vector<Eigen::Vector3d>& a,
                            const std::vector<Eigen::Vector3d>& b);

}  // namespace stlio::eval
