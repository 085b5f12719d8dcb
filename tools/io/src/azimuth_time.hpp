#pragma once
// Internal: per-point times of a spinning LiDAR's sweep reconstructed from the azimuth, for clouds
// that carry no time field. Only an approximation (it assumes a constant spin rate and that points
// arrive in firing order), hence opt-in.
#include <cstdint>
#include <vector>

namespace stlio::io::detail {

struct AzimuthPoint {
  float x = 0.f;
  float y = 0.f;
  uint32_t group = 0;  // ring (or row of an organised cloud): each is unwrapped on its own
};

// Angle (rad) swept in the rotation direction since the first point, per point, in input order.
// Within a group the angle is unwrapped step by step, so a sweep slightly longer than a turn keeps
// growing past 2*pi. A group's first point is placed in [-pi/2, 3*pi/2) relative to the first
// point: lasers fire a little ahead of or behind each other, so a small negative angle means
// "just before the first point", not "a full turn later".
std::vector<double> sweptAngles(const std::vector<AzimuthPoint>& points, bool clockwise);

}  // namespace stlio::io::detail
