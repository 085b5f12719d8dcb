#pragma once
// Dynamic detection and static-map building with poses given from outside instead of estimated
// (the paper's mapping benchmark runs with ground-truth poses): each scan is undistorted with the
// pose at every point's time, downsampled, classified once against M_t at its end pose, then
// goes through the same spatial consistency check and static map as Lio's scans. No IMU, no
// registration. Plain data in and out.
#include <memory>

#include "stlio/core/lio.hpp"
#include "stlio/core/pose_track.hpp"

namespace stlio {

class PosedMapping {
 public:
  // Uses body_T_lidar, the range limits, downsample_voxel, the LiDAR noise, `dynamic` (mode off:
  // every point STATIC), `mapping` and `map` (M_v, kept as Lio keeps it for the long-term test of
  // the map-building stage) of the config; the rest is for registration.
  explicit PosedMapping(const LioConfig& config);
  ~PosedMapping();

  // One scan, in time order. The result is as Lio's: labels per input point, map delta, the
  // track's pose at scan end (covariance zero). A scan the track does not cover (a point time
  // outside it) gets no pose, every label FILTERED and a message saying so.
  ScanResult process(const Scan& scan, const PoseTrack& track);

  const StaticMap& staticMap() const;
  LioMemory memory() const;  // as Lio::memory()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
