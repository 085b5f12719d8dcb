#include "azimuth_time.hpp"

#include <cmath>
#include <unordered_map>

namespace stlio::io::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// Maps angle into [low, low + 2*pi).
double wrapFrom(double angle, double low) {
  double wrapped = std::fmod(angle - low, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped + low;
}

struct GroupState {
  double last_azimuth = 0.0;
  double swept = 0.0;
};

}  // namespace

std::vector<double> sweptAngles(const std::vector<AzimuthPoint>& points, bool clockwise) {
  std::vector<double> swept(points.size(), 0.0);
  if (points.empty()) return swept;
  const double direction = clockwise ? -1.0 : 1.0;
  const double first = std::atan2(points[0].y, points[0].x);
  std::unordered_map<uint32_t, GroupState> groups;
  for (size_t i = 0; i < points.size(); ++i) {
    const double azimuth = std::atan2(points[i].y, points[i].x);
    auto [it, is_new] = groups.try_emplace(points[i].group);
    GroupState& state = it->second;
    if (is_new) {
      state.swept = wrapFrom(direction * (azimuth - first), -kPi / 2.0);
    } else {
      state.swept += wrapFrom(direction * (azimuth - state.last_azimuth), -kPi);
    }
    state.last_azimuth = azimuth;
    swept[i] = state.swept;
  }
  return swept;
}

}  // namespace stlio::io::detail
