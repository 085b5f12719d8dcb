// The probabilistic point-to-plane match: the most likely plane leaf of p's root voxel and of the
// neighbouring voxel p is close to, gated by the residual's own uncertainty.
#include <cmath>

#include "stlio/core/voxel_map.hpp"
#include "voxel_map_impl.hpp"

namespace stlio {
namespace {

using voxel_map_detail::MatchPlane;
using voxel_map_detail::Vector6d;

// A point within this fraction of the edge from a face (a quarter, as in VoxelMap) may belong to
// a plane of the neighbouring voxel as much as to one of its own.
constexpr double kNeighbourMargin = 0.25;
// Residual variances below (1 um)^2 only arise from zero point and plane covariances; the floor
// keeps the gate and the likelihood finite for such noise-free input.
constexpr double kMinResidualVariance = 1e-12;

struct Candidate {
  const MatchPlane* plane = nullptr;
  double distance = 0, variance = 0;
};

// Scores the plane leaves of one root voxel against p; keeps the most likely in `best`.
void scorePlanes(const voxel_map_detail::RootEntry& root, const PointWithCov& p, double gate,
                 Candidate& best) {
  const double gate2 = gate * gate;
  for (int32_t i = 0; i < root.plane_count; ++i) {
    const MatchPlane& plane = root.planes[i];
    const Eigen::Vector3d q = p.point - plane.center;
    const double d = plane.normal.dot(q);
    // Beyond the plane's extent (VoxelMap's gate on the in-plane distance).
    if (q.squaredNorm() - d * d > gate2 * plane.radius2) continue;
    const Vector6d& c = plane.normal_cov;
    const double q_cnn_q = c(0) * q(0) * q(0) + c(3) * q(1) * q(1) + c(5) * q(2) * q(2) +
                           2 * (c(1) * q(0) * q(1) + c(2) * q(0) * q(2) + c(4) * q(1) * q(2));
    const double variance = std::max(q_cnn_q - 2 * q.dot(plane.cross) + plane.center_var +
                                         plane.normal.dot(p.cov * plane.normal),
                                     kMinResidualVariance);
    if (!(d * d < gate2 * variance)) continue;
    // Likelihood exp(-d^2 / 2 s^2) / s, compared through its log (no underflow):
    // this one wins iff d_b^2 / s_b^2 - d^2 / s^2 > log(s^2 / s_b^2). One log per comparison,
    // none for the first candidate (the usual case).
    if (best.plane && !(best.distance * best.distance / best.variance - d * d / variance >
                        std::log(variance / best.variance))) {
      continue;
    }
    best = {&plane, d, variance};
  }
}

}  // namespace

std::optional<PlaneMatch> VoxelMap::match(const PointWithCov& p) const {
  const Impl& m = *impl_;
  const std::optional<VoxelKey> key = voxelKeyOf(p.point, m.inverse_size);
  if (!key || !p.cov.allFinite()) return std::nullopt;

  // The neighbour toward p's position in its voxel, shifted on every axis where p is within the
  // margin of a face (one voxel, possibly diagonal, as VoxelMap does).
  const int32_t own[3] = {key->x, key->y, key->z};
  int32_t near[3] = {key->x, key->y, key->z};
  bool shifted = false;
  for (int a = 0; a < 3; ++a) {
    const double f = p.point(a) * m.inverse_size - own[a];  // in [0, 1)
    if (f < kNeighbourMargin) {
      --near[a];
      shifted = true;
    } else if (f > 1 - kNeighbourMargin) {
      ++near[a];
      shifted = true;
    }
  }
  // Both lookups, then both plane lists requested before either is read: the cache misses of
  // the two voxels overlap instead of adding up.
  const voxel_map_detail::RootEntry* roots[2] = {
      m.find(*key), shifted ? m.find(VoxelKey{near[0], near[1], near[2]}) : nullptr};
  for (const voxel_map_detail::RootEntry* root : roots) {
    if (root && root->plane_count > 0) __builtin_prefetch(root->planes);
  }
  Candidate best;
  for (const voxel_map_detail::RootEntry* root : roots) {
    if (root) scorePlanes(*root, p, m.config.sigma_gate, best);
  }
  if (!best.plane) return std::nullopt;
  PlaneMatch match;
  match.plane = best.plane->plane;
  match.distance = best.distance;
  match.sigma = std::sqrt(best.variance);
  return match;
}

}  // namespace stlio
