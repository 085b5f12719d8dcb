#include "scan_mapping.hpp"

#include "stage_clock.hpp"

namespace stlio {

void mapScan(StaticMapping& mapping, const Scan& scan, const Eigen::Isometry3d& world_T_body,
             const std::vector<Eigen::Vector3d>& body, const Downsampled& ds,
             const VoxelDownsampler& made_ds, const std::vector<Stability>* stability,
             ScanResult& result) {
  const auto t0 = Clock::now();
  StaticMappingOutput mapped = mapping.process(scan.end_time, world_T_body, body, ds,
                                               made_ds.lastVoxel(), stability, &made_ds);
  for (size_t i = 0; i < scan.points.size(); ++i)
    result.labels[scan.points[i].index] = mapped.labels[i];
  result.map_delta = std::move(mapped.delta);
  result.mapping = mapped.counts;
  result.times.mapping_parts = mapped.times;
  result.times.mapping = msSince(t0);
}

}  // namespace stlio
