#pragma once
// The spatio-temporal normal of a point: fit a hyperplane to its neighbourhood in (x, y, z, s*t)
// and take its unit normal n = (a, b, c, d). For a surface moving at v m/s along its normal,
// |d| = (v/s) / sqrt(1 + (v/s)^2), so a static surface gives d ~ 0 and |d| grows with speed.
//
// A neighbourhood that cannot tell motion from a new surface (too few points, too few frames, no
// time spread: the eigenvector is then pure time and |d| ~ 1) is flagged unreliable instead of
// dynamic; the caller decides what unreliable points mean for it.
#include <Eigen/Core>
#include <vector>

#include "stlio/core/temporal_window_map.hpp"

namespace stlio {

struct SpatioTemporalNormalConfig {
  double time_scale = 1.0;     // s, metres per second: 1 m of space weighs as 1 s of time
  double max_distance = 1.0;   // m; neighbours farther from the query (3-D) are ignored
  int min_neighbours = 10;     // gated neighbours needed, the query itself not counted
  int min_frames = 3;          // distinct frames among them
  double min_time_std = 1e-3;  // s; a smaller spread of the times counts as no spread
  // A fit whose residual variance is at least this share of the (scaled) time variance is
  // unreliable: its smallest direction is time itself, i.e. the history is too short to show
  // motion against the neighbourhood's own 3-D extent (an edge or a corner in the first frames,
  // anything in a coarse cube). A moving plane leaves only the noise: a tiny share.
  double max_time_residual_share = 0.5;
};

struct SpatioTemporalNormal {
  bool reliable = false;
  double d_abs = 0.0;                                // |n(3)|; 0 when unreliable
  Eigen::Vector4d normal = Eigen::Vector4d::Zero();  // unit, d >= 0; zero when unreliable
  // Smallest eigenvalue of the 4-D covariance (m^2, time scaled): the spread off the fitted
  // hyperplane. Large when no single moving plane explains the neighbourhood.
  double residual_variance = 0.0;
  int neighbours = 0;  // gated neighbours used
  int frames = 0;      // distinct frames among them
};

// Covariance of the gated neighbours plus the query (x, y, z, t) itself, smallest eigenvector.
// Works in coordinates relative to the query, so absolute (epoch) times lose no precision.
SpatioTemporalNormal spatioTemporalNormal(const Eigen::Vector3d& query_point, double query_time,
                                          const std::vector<Neighbour>& neighbours,
                                          const SpatioTemporalNormalConfig& config = {});

// The same fit split in two, so a neighbourhood gathered once serves a query that moves (the
// pose iterate changes inside the IEKF loop while the window's points stay put): the gated
// neighbours' raw moments about an origin, then the query added as a rank-one term. The gate is
// applied about the origin; the query's time is fixed at gathering (it is the point's own time).
struct NeighbourhoodMoments {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world (m): where the gate was centred
  double query_time = 0.0;                           // absolute (s)
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();     // of (p - origin, s * (t - query_time))
  Eigen::Matrix4d sum_outer = Eigen::Matrix4d::Zero();
  int neighbours = 0;  // gated, the query not counted
  int frames = 0;      // distinct frames among them
};

NeighbourhoodMoments gatherMoments(const Eigen::Vector3d& origin, double query_time,
                                   const std::vector<Neighbour>& neighbours,
                                   const SpatioTemporalNormalConfig& config = {});

// The normal of the gathered neighbourhood plus the query at `query_point` (world).
SpatioTemporalNormal normalWithQuery(const NeighbourhoodMoments& moments,
                                     const Eigen::Vector3d& query_point,
                                     const SpatioTemporalNormalConfig& config = {});

// Dynamic evidence only: a reliable normal whose time component exceeds the threshold (0.1 is
// about 5.7 deg, about 0.1 m/s at time_scale 1). Unreliable results are never "unstable" here.
inline bool isUnstable(const SpatioTemporalNormal& n, double threshold = 0.1) {
  return n.reliable && n.d_abs > threshold;
}

}  // namespace stlio
