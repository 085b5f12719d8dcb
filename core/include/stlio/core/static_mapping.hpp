#pragma once
// The map-building stage after registration, one scan at a time: labels from the downsampled
// scan spread to every raw point, the spatial consistency check against M_scc, then M_scc and
// the static map updated with the final labels. Plain data in and out.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "stlio/core/short_term_static_map.hpp"
#include "stlio/core/spatial_consistency.hpp"
#include "stlio/core/stability_classifier.hpp"
#include "stlio/core/static_map.hpp"
#include "stlio/core/voxel_downsample.hpp"

namespace stlio {

struct StaticMappingConfig {
  SpatialConsistencyConfig consistency;
  StaticMapConfig map;
};

struct StaticMappingCounts {
  int clusters = 0, dynamic = 0, false_positive = 0, too_small = 0, outliers = 0;
  int noise_points = 0;      // isolated unstable raw points
  int grown_points = 0;      // UNRELIABLE raw points taken into confirmed objects
  int long_term_points = 0;  // unstable downsampled points on long-held M_v planes: STATIC
  size_t map_points = 0, scc_static_voxels = 0;
};

// Wall-clock ms of process()'s parts: the labels (points to the world, label upsampling, the
// spatial consistency check, the points for the maps), then M_scc's update and the static map's,
// which run concurrently.
struct StaticMappingTimes {
  double labels = 0, scc_map = 0, static_map = 0;
};

struct StaticMappingOutput {
  std::vector<uint8_t> labels;  // per point of the input cloud: STATIC/DYNAMIC/UNRELIABLE/FILTERED
  MapDelta delta;
  StaticMappingCounts counts;
  StaticMappingTimes times;
};

class StaticMapping {
 public:
  explicit StaticMapping(const StaticMappingConfig& config = {});
  ~StaticMapping();
  StaticMapping(StaticMapping&&) noexcept;
  StaticMapping& operator=(StaticMapping&&) noexcept;

  // body: the scan's points (body frame, the frame `ds` was computed in, edge `voxel`); points
  // outside ds (represented_by -1) are FILTERED. stability: per kept point, or nullptr when there
  // is no dynamic detection (every point STATIC). time: the scan's (s), for M_scc's lifetime.
  // made_ds (optional): the downsampler whose last run made ds, its voxel table reused for the
  // label upsampling (it must have run at edge `voxel`).
  StaticMappingOutput process(double time, const Eigen::Isometry3d& world_T_body,
                              const std::vector<Eigen::Vector3d>& body, const Downsampled& ds,
                              double voxel, const std::vector<Stability>* stability,
                              const VoxelDownsampler* made_ds = nullptr);

  const StaticMap& map() const;
  const ShortTermStaticMap& shortTerm() const;

 private:
  StaticMappingConfig config_;
  ShortTermStaticMap short_term_;
  StaticMap map_;
};

}  // namespace stlio
