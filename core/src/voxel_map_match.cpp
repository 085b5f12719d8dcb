// The probabilistic point-to-plane match: the most likely plane leaf of p's root voxel and of the
// neighbouring voxel p is close to, gated by the residual's own uncertainty.
#include <cmath>
#include <limits>

#include "stlio/core/voxel_map.hpp"
#include "voxel_map_impl.hpp"

namespace stlio {
namespace {

using voxel_map_detail::MatchPlane;
using voxel_map_detail::Vector6d;
using voxel_map_detail::RootKey;
using voxel_map_detail::VoxelTree;

// A point within this fraction of the edge from a face (a quarter, as in VoxelMap) may belong to
// a plane of the neighbouring voxel as much as to one of its own.
constexpr double kNeighbourMargin = 0.25;
// Residual variances below (1 um)^2 only arise from zero point and plane covariances; the floor
// keeps the gate and the likelihood finite for such noise-free input.
constexpr double kMinResidualVariance = 1e-12;

struct Candidate {
  const VoxelTree* tree = nullptr;
  int32_t node = -1;
  double score = -std::numeric_limits<double>::infinity();  // log-likelihood
  double distance = 0, variance = 0;
};

// Scores the plane leaves of one root voxel against p; keeps the most likely in `best`.
void scorePlanes(const VoxelTree& tree, const PointWithCov& p, double gate, Candidate& best) {
  const double gate2 = gate * gate;
  for (const MatchPlane& plane : tree.planes()) {
    const Eigen::Vector3d q = p.point - plane.center;
    const double d = plane.normal.dot(q);
    // Beyond the plane's extent (VoxelMap's gate on the in-plane distance).
    if (q.squaredNorm() - d * d > gate2 * plane.radius2) continue;
    const Vector6d& c = plane.normal_cov;
    const double q_cnn_q = c(0) * q(0) * q(0) + c(3) * q(1) * q(1) + c(5) * q(2) * q(2) +
                           2 * (c(1) * q(0) * q(1) + c(2) * q(0) * q(2) + c(4) * q(1) * q(2));
    const double variance =
        std::max(q_cnn_q - 2 * q.dot(plane.cross) + plane.center_var +
                     plane.normal.dot(p.cov * plane.normal),
                 kMinResidualVariance);
    if (!(d * d < gate2 * variance)) continue;
    // log of exp(-d^2 / 2 s^2) / s: comparing logs cannot underflow.
    const double score = -0.5 * (d * d / variance + std::log(variance));
    if (score > best.score) best = {&tree, plane.node, score, d, variance};
  }
}

}  // namespace

std::optional<PlaneMatch> VoxelMap::match(const PointWithCov& p) const {
  const Impl& m = *impl_;
  const std::optional<RootKey> key = voxel_map_detail::rootKeyOf(p.point, m.inverse_size);
  if (!key || !p.cov.allFinite()) return std::nullopt;
  Candidate best;
  const double gate = m.config.sigma_gate;
  if (const VoxelTree* tree = m.find(*key)) scorePlanes(*tree, p, gate, best);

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
  if (shifted) {
    if (const VoxelTree* tree = m.find(RootKey{near[0], near[1], near[2]})) {
      scorePlanes(*tree, p, gate, best);
    }
  }
  if (!best.tree) return std::nullopt;
  PlaneMatch match;
  match.plane = best.tree->plane(best.node);
  match.distance = best.distance;
  match.sigma = std::sqrt(best.variance);
  return match;
}

}  // namespace stlio
