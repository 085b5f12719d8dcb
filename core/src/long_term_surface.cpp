#include "stlio/core/long_term_surface.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <functional>
#include <stdexcept>

namespace stlio {
namespace {
constexpr double kHalfPi = 1.57079632679489661923;
}  // namespace

int returnLongTermSurfaces(const VoxelMap& map, const Eigen::Isometry3d& world_T_body,
                           const std::vector<RegistrationPoint>& points,
                           const LongTermSurfaceConfig& config, std::vector<Stability>& stability) {
  if (points.size() != stability.size())
    throw std::invalid_argument("returnLongTermSurfaces: points and stability differ in size");
  if (config.min_scans <= 0) return 0;
  const Eigen::Matrix3d R = world_T_body.linear();
  // cos(pi/2) is not exactly 0: a vertical plane's normal would fail "any tilt".
  const double min_normal_z = config.max_tilt >= kHalfPi ? -1.0 : std::cos(config.max_tilt);
  const double max_z = world_T_body.translation().z() - config.min_depth;
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, points.size(), 256), 0,
      [&](const tbb::blocked_range<size_t>& range, int returned) {
        for (size_t i = range.begin(); i < range.end(); ++i) {
          if (stability[i] != Stability::kUnstable) continue;
          PointWithCov p;
          p.point = world_T_body * points[i].body;
          if (!(p.point.z() <= max_z)) continue;
          p.cov = R * points[i].body_cov * R.transpose();
          const std::optional<PlaneMatch> m = map.match(p);
          if (m && m->plane.scans >= config.min_scans &&
              std::abs(m->plane.normal.z()) >= min_normal_z &&
              std::abs(m->distance) <= config.max_sigma * m->sigma) {
            stability[i] = Stability::kStable;
            ++returned;
          }
        }
        return returned;
      },
      std::plus<int>());
}

}  // namespace stlio
