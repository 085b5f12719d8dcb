#include "stlio/core/static_mapping.hpp"

#include <tbb/parallel_invoke.h>

#include <stdexcept>

#include "stage_clock.hpp"
#include "stlio/core/label_upsampling.hpp"
#include "stlio/core/point_label.hpp"

namespace stlio {

StaticMapping::StaticMapping(const StaticMappingConfig& config)
    : config_(config), short_term_(config.consistency.short_term), map_(config.map) {}
StaticMapping::~StaticMapping() = default;
StaticMapping::StaticMapping(StaticMapping&&) noexcept = default;
StaticMapping& StaticMapping::operator=(StaticMapping&&) noexcept = default;

StaticMappingOutput StaticMapping::process(double time, const Eigen::Isometry3d& world_T_body,
                                           const std::vector<Eigen::Vector3d>& body,
                                           const Downsampled& ds, double voxel,
                                           const std::vector<Stability>* stability,
                                           const VoxelDownsampler* made_ds) {
  if (made_ds && made_ds->lastVoxel() != voxel)
    throw std::invalid_argument("StaticMapping::process: the downsampler ran at another voxel");
  const auto start = Clock::now();
  StaticMappingOutput out;
  std::vector<Eigen::Vector3d> world(body.size());
  for (size_t i = 0; i < body.size(); ++i) world[i] = world_T_body * body[i];
  if (stability) {
    std::vector<uint8_t> classes(stability->size());
    for (size_t k = 0; k < classes.size(); ++k) classes[k] = static_cast<uint8_t>((*stability)[k]);
    const auto unstable = static_cast<uint8_t>(Stability::kUnstable);
    const std::vector<int32_t> source =
        made_ds ? nearestRepresentatives(body, ds, *made_ds, classes, unstable)
                : nearestRepresentatives(body, ds, voxel, classes, unstable);
    std::vector<Eigen::Vector3d> ds_world(ds.kept.size());
    for (size_t k = 0; k < ds.kept.size(); ++k) ds_world[k] = world[ds.kept[k]];
    SpatialConsistencyConfig consistency = config_.consistency;
    if (consistency.grow_distance < 0) consistency.grow_distance = 2.0 * voxel;
    SpatialConsistencyResult scc =
        spatialConsistencyCheck(world, source, ds_world, *stability, short_term_, consistency);
    out.labels = std::move(scc.labels);
    out.counts.clusters = static_cast<int>(scc.clusters.size());
    out.counts.noise_points = scc.noise_points;
    out.counts.grown_points = scc.grown_points;
    for (const ClusterSummary& c : scc.clusters) {
      out.counts.dynamic += c.verdict == ClusterVerdict::kDynamic;
      out.counts.false_positive += c.verdict == ClusterVerdict::kFalsePositive;
      out.counts.too_small += c.verdict == ClusterVerdict::kTooSmall;
      out.counts.outliers +=
          c.verdict == ClusterVerdict::kTooLarge || c.verdict == ClusterVerdict::kElongated;
    }
  } else {
    out.labels.assign(body.size(), kFiltered);
    for (size_t i = 0; i < body.size(); ++i)
      if (ds.represented_by[i] >= 0) out.labels[i] = kStatic;
  }
  std::vector<Eigen::Vector3d> static_points, dynamic_points;
  static_points.reserve(world.size());
  for (size_t i = 0; i < world.size(); ++i) {
    if (out.labels[i] == kStatic) static_points.push_back(world[i]);
    if (out.labels[i] == kDynamic) dynamic_points.push_back(world[i]);
  }
  out.times.labels = msSince(start);
  // Independent of each other, and each a stream of hash lookups: one per core. This thread
  // takes M_scc first (parallel_invoke runs its last task here and offers the others), so that a
  // core that comes free later (from M_v's update, alongside in Lio) finds the static map's
  // shard fills still to share, not M_scc's one task left over.
  tbb::parallel_invoke(
      [&] {
        const auto t = Clock::now();
        out.delta = map_.update(static_points, dynamic_points);
        out.times.static_map = msSince(t);
      },
      [&] {
        const auto t = Clock::now();
        short_term_.update(time, world_T_body.translation(), static_points);
        out.times.scc_map = msSince(t);
      });
  out.counts.map_points = map_.size();
  out.counts.scc_static_voxels = short_term_.staticVoxelCount();
  return out;
}

const StaticMap& StaticMapping::map() const { return map_; }
const ShortTermStaticMap& StaticMapping::shortTerm() const { return short_term_; }

}  // namespace stlio
