#pragma once
// Density-based clustering (DBSCAN, Ester et al. 1996) of 3-D points: a point with at least
// `min_points` points (itself included) within `eps` is a core point; core points within eps of
// each other share a cluster, and non-core points within eps of one join it; the rest is noise.
//
// Written here rather than taken from a library: Debian's candidates (mlpack, PCL) are heavy to
// build against for one function, and a hash grid of eps cells makes it linear in the points.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace stlio {

struct DbscanConfig {
  double eps = 1.0;    // m
  int min_points = 3;  // neighbours within eps, the point itself counted, to be a core point
};

struct Clustering {
  std::vector<int32_t> cluster;  // per point: cluster id 0.., or -1 for noise
  int count = 0;                 // clusters
};

// Deterministic: clusters are numbered in the order of their first core point in the input, and
// a border point joins the first cluster that reaches it. Non-finite points are noise.
// Throws std::invalid_argument for a non-positive eps or min_points.
Clustering dbscan(const std::vector<Eigen::Vector3d>& points, const DbscanConfig& config);

}  // namespace stlio
