#include "stlio/core/spatial_consistency.hpp"

#include <tsl/robin_map.h>
#include <tsl/robin_set.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "stlio/core/point_label.hpp"
#include "voxel_key.hpp"

namespace stlio {
namespace {

uint8_t labelOf(Stability s) {
  switch (s) {
    case Stability::kStable:
      return kStatic;
    case Stability::kUnstable:
      return kDynamic;
    case Stability::kUnreliable:
      break;
  }
  return kUnreliable;
}

ClusterVerdict shapeVerdict(const ClusterSummary& c, const SpatialConsistencyConfig& config) {
  if (c.raw_points < config.min_cluster_points) return ClusterVerdict::kTooSmall;
  if (c.raw_points > config.max_cluster_points) return ClusterVerdict::kTooLarge;
  Eigen::Vector3d edge = (c.max - c.min).cwiseMax(1e-3);  // a flat cluster still has a box
  if (edge.prod() > config.max_box_volume) return ClusterVerdict::kTooLarge;
  std::sort(edge.data(), edge.data() + 3);
  if (edge(2) / edge(1) > config.max_elongation) return ClusterVerdict::kElongated;
  return ClusterVerdict::kDynamic;
}

// Confirmed objects take in their UNRELIABLE neighbours within grow_distance (one step, no
// chaining): the parts of a moving object seen for the first time (the front of a car coming
// into view) have no history for the 4-D test, the rest of it has. Points in static M_scc
// voxels are not taken.
void growObjects(const std::vector<Eigen::Vector3d>& ds_world,
                 const std::vector<Stability>& ds_stability, const Clustering& clustering,
                 const std::vector<int32_t>& slot, const std::vector<int32_t>& source,
                 const ShortTermStaticMap& scc, const SpatialConsistencyConfig& config,
                 SpatialConsistencyResult& out) {
  const double inverse = 1.0 / config.grow_distance;
  const double reach2 = config.grow_distance * config.grow_distance;
  tsl::robin_map<VoxelKey, std::vector<uint32_t>, VoxelKeyHash> dynamic_cells;
  const auto clusterOf = [&](size_t k) {
    return slot[k] < 0 ? -1 : clustering.cluster[static_cast<size_t>(slot[k])];
  };
  // Per confirmed object, the box of its points grown by grow_distance: a candidate outside
  // every box has no object point within reach, and most candidates (every point without
  // history) are far from all objects, so they skip the 27 cell lookups.
  struct Reach {
    Eigen::Vector3d min, max;
  };
  std::vector<Reach> reach(
      out.clusters.size(),
      Reach{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
            Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())});
  for (size_t k = 0; k < ds_world.size(); ++k) {
    const int32_t c = clusterOf(k);
    if (c < 0 || out.clusters[static_cast<size_t>(c)].verdict != ClusterVerdict::kDynamic) continue;
    if (const std::optional<VoxelKey> key = voxelKeyOf(ds_world[k], inverse)) {
      dynamic_cells[*key].push_back(static_cast<uint32_t>(k));
      Reach& r = reach[static_cast<size_t>(c)];
      r.min = r.min.cwiseMin(ds_world[k]);
      r.max = r.max.cwiseMax(ds_world[k]);
    }
  }
  if (dynamic_cells.empty()) return;
  std::vector<Reach> boxes;
  const double pad = 1.000001 * config.grow_distance;  // a little over: rounding never excludes
  for (const Reach& r : reach)
    if (r.min.x() <= r.max.x()) boxes.push_back(Reach{r.min.array() - pad, r.max.array() + pad});
  const auto inReach = [&](const Eigen::Vector3d& p) {
    for (const Reach& r : boxes)
      if ((p.array() >= r.min.array()).all() && (p.array() <= r.max.array()).all()) return true;
    return false;
  };
  std::vector<uint8_t> grown(ds_world.size(), 0);
  for (size_t k = 0; k < ds_world.size(); ++k) {
    // Candidates: no history, isolated unstable points and too-small clusters; not outliers.
    const int32_t c = clusterOf(k);
    const bool candidate =
        ds_stability[k] == Stability::kUnreliable ||
        (ds_stability[k] == Stability::kUnstable &&
         (c < 0 || out.clusters[static_cast<size_t>(c)].verdict == ClusterVerdict::kTooSmall));
    if (!candidate || !inReach(ds_world[k])) continue;
    const std::optional<VoxelKey> key = voxelKeyOf(ds_world[k], inverse);
    if (!key) continue;
    bool near = false;
    for (int dx = -1; dx <= 1 && !near; ++dx)
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dz = -1; dz <= 1 && !near; ++dz) {
          const auto it = dynamic_cells.find(VoxelKey{key->x + dx, key->y + dy, key->z + dz});
          if (it == dynamic_cells.end()) continue;
          for (uint32_t j : it->second)
            if ((ds_world[j] - ds_world[k]).squaredNorm() <= reach2) {
              near = true;
              break;
            }
        }
    grown[k] = near && !scc.isStatic(ds_world[k]);
  }
  for (size_t i = 0; i < source.size(); ++i) {
    if (source[i] < 0 || out.labels[i] != kUnreliable || !grown[static_cast<size_t>(source[i])])
      continue;
    out.labels[i] = kDynamic;
    ++out.grown_points;
  }
}

}  // namespace

SpatialConsistencyResult spatialConsistencyCheck(const std::vector<Eigen::Vector3d>& raw_world,
                                                 const std::vector<int32_t>& source,
                                                 const std::vector<Eigen::Vector3d>& ds_world,
                                                 const std::vector<Stability>& ds_stability,
                                                 const ShortTermStaticMap& scc,
                                                 const SpatialConsistencyConfig& config) {
  if (source.size() != raw_world.size() || ds_stability.size() != ds_world.size())
    throw std::invalid_argument("spatialConsistencyCheck: sizes differ");
  SpatialConsistencyResult out;
  out.labels.assign(raw_world.size(), kFiltered);
  for (size_t i = 0; i < raw_world.size(); ++i)
    if (source[i] >= 0 && raw_world[i].allFinite())
      out.labels[i] = labelOf(ds_stability[static_cast<size_t>(source[i])]);
  if (!config.enabled) return out;

  // Cluster the unstable downsampled points.
  std::vector<uint32_t> unstable;
  std::vector<Eigen::Vector3d> unstable_points;
  std::vector<int32_t> slot(ds_world.size(), -1);
  for (size_t k = 0; k < ds_world.size(); ++k) {
    if (ds_stability[k] != Stability::kUnstable) continue;
    slot[k] = static_cast<int32_t>(unstable.size());
    unstable.push_back(static_cast<uint32_t>(k));
    unstable_points.push_back(ds_world[k]);
  }
  const Clustering clustering = dbscan(unstable_points, config.cluster);
  out.clusters.resize(static_cast<size_t>(clustering.count));
  const double inverse = 1.0 / scc.voxelSize();
  std::vector<tsl::robin_set<VoxelKey, VoxelKeyHash>> voxels(out.clusters.size());
  std::vector<int32_t> cluster_of(raw_world.size(), -1);
  for (size_t i = 0; i < raw_world.size(); ++i) {
    if (out.labels[i] != kDynamic) continue;
    const int32_t c = clustering.cluster[static_cast<size_t>(slot[static_cast<size_t>(source[i])])];
    if (c < 0) {
      out.labels[i] = kUnreliable;  // isolated: not an object
      ++out.noise_points;
      continue;
    }
    cluster_of[i] = c;
    ClusterSummary& s = out.clusters[static_cast<size_t>(c)];
    const Eigen::Vector3d& p = raw_world[i];
    if (s.raw_points++ == 0) s.min = s.max = p;
    s.min = s.min.cwiseMin(p);
    s.max = s.max.cwiseMax(p);
    if (const std::optional<VoxelKey> k = voxelKeyOf(p, inverse))
      voxels[static_cast<size_t>(c)].insert(*k);
  }
  const double size = scc.voxelSize();
  for (size_t c = 0; c < out.clusters.size(); ++c) {
    ClusterSummary& s = out.clusters[c];
    s.verdict = shapeVerdict(s, config);
    size_t static_voxels = 0;
    for (const VoxelKey& k : voxels[c])
      static_voxels += scc.isStatic((Eigen::Vector3d(k.x, k.y, k.z).array() + 0.5) * size);
    s.static_share = voxels[c].empty() ? 0.0 : double(static_voxels) / double(voxels[c].size());
    if (s.verdict == ClusterVerdict::kDynamic && s.static_share >= config.static_overlap)
      s.verdict = ClusterVerdict::kFalsePositive;
  }
  for (size_t i = 0; i < raw_world.size(); ++i) {
    if (cluster_of[i] < 0) continue;
    switch (out.clusters[static_cast<size_t>(cluster_of[i])].verdict) {
      case ClusterVerdict::kDynamic:
        break;
      case ClusterVerdict::kFalsePositive:
        out.labels[i] = kStatic;
        break;
      default:
        out.labels[i] = kUnreliable;
        break;
    }
  }
  if (config.grow_distance > 0)
    growObjects(ds_world, ds_stability, clustering, slot, source, scc, config, out);
  return out;
}

}  // namespace stlio
