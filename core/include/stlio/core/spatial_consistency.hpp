#pragma once
// The spatial consistency check (the paper's SCC): unstable points become confirmed DYNAMIC
// objects or return to STATIC. The downsampled unstable points are clustered (DBSCAN); each
// cluster, counted in the raw points it labels, gets a bounding box. A cluster too small to be
// an object, or whose box is too big or too elongated to be one, is not confirmed (UNRELIABLE).
// The others are compared with the short-term static map M_scc: a cluster whose voxels were
// mostly static lately is a false positive (a surface seen anew, a change of scan pattern) and
// returns to STATIC; otherwise it is DYNAMIC, and takes in the UNRELIABLE points within
// grow_distance of it that M_scc does not hold static (parts seen for the first time).
//
// The overlap is counted on the cluster's own M_scc voxels, not on its box volume: a box around
// a car also holds the road under it, which is static and would make every car look static.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "stlio/core/dbscan.hpp"
#include "stlio/core/long_term_surface_config.hpp"
#include "stlio/core/short_term_static_map.hpp"
#include "stlio/core/stability_classifier.hpp"

namespace stlio {

struct SpatialConsistencyConfig {
  bool enabled = true;  // false: unstable points are DYNAMIC as they are
  // On the downsampled unstable points, whose spacing is the downsampling voxel: eps must span it.
  DbscanConfig cluster{1.0, 3};
  int min_cluster_points = 5;        // raw points; fewer: not an object (UNRELIABLE)
  int max_cluster_points = 1000000;  // raw points; more: an outlier (UNRELIABLE)
  // m^3; a larger box is an outlier. A whole truck is ~90, and a cluster also holds what the
  // 4-D test flags next to the object (100 cut OS1-128 DA from 76 to 66 %).
  double max_box_volume = 400.0;
  double max_elongation = 10.0;  // longest / middle box edge; above it an outlier
  double static_overlap = 0.7;   // share of the cluster's voxels static in M_scc: false positive
  // m; 0: off. A confirmed object takes in the UNRELIABLE points this close to it (parts seen
  // for the first time, without history) unless M_scc holds them static. Negative: twice the
  // downsampling voxel (StaticMapping resolves it; spatialConsistencyCheck treats it as off).
  double grow_distance = -1.0;
  ShortTermStaticMapConfig short_term;  // M_scc
  // Before the clustering, applied by Lio and PosedMapping (they keep M_v; the check itself
  // ignores it): unstable points on ground that M_v has held return to STATIC.
  LongTermSurfaceConfig long_term;
};

enum class ClusterVerdict : uint8_t { kDynamic, kFalsePositive, kTooSmall, kTooLarge, kElongated };

struct ClusterSummary {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  // box, world
  int raw_points = 0;
  double static_share = 0;  // of its M_scc voxels, static
  ClusterVerdict verdict = ClusterVerdict::kDynamic;
};

struct SpatialConsistencyResult {
  std::vector<uint8_t> labels;  // per raw point: kStatic / kDynamic / kUnreliable (kFiltered: none)
  std::vector<ClusterSummary> clusters;
  int noise_points = 0;  // unstable raw points in no cluster (isolated): UNRELIABLE
  int grown_points = 0;  // UNRELIABLE raw points taken into a confirmed object: DYNAMIC
};

// raw_world: the raw points (world frame; non-finite ones are FILTERED); source: per raw point,
// the downsampled point that labels it (-1: FILTERED); ds_world / ds_stability: the downsampled
// points and their registration-level stability. `scc` is only read.
SpatialConsistencyResult spatialConsistencyCheck(const std::vector<Eigen::Vector3d>& raw_world,
                                                 const std::vector<int32_t>& source,
                                                 const std::vector<Eigen::Vector3d>& ds_world,
                                                 const std::vector<Stability>& ds_stability,
                                                 const ShortTermStaticMap& scc,
                                                 const SpatialConsistencyConfig& config);

}  // namespace stlio
