#pragma once
// What turns the run's scans into results: the estimator (stlio::Lio, fed IMU and scans), or,
// with poses given from outside (stlio-run --poses, benchmark frames), stlio::PosedMapping, which
// needs no IMU and processes each scan as it comes.
#include <memory>
#include <optional>
#include <vector>

#include "stlio/core/lio.hpp"
#include "stlio/core/posed_mapping.hpp"

namespace stlio::run {

class ScanProcessor {
 public:
  enum class Source { kEstimator, kGivenPoses, kFramePoses };
  // kGivenPoses needs `poses`; kFramePoses takes each scan's pose with it (addFrame).
  ScanProcessor(const LioConfig& config, Source source, std::optional<PoseTrack> poses = {});
  void addImu(const ImuSample& sample);  // ignored with given poses
  void addScan(Scan scan);
  // kFramePoses: a scan whose points all share one time and one body pose.
  void addFrame(const Scan& scan, const Eigen::Isometry3d& world_T_body);
  std::vector<ScanResult> takeReady();  // results that can be had now, in scan order
  std::vector<ScanResult> flush();      // the rest, at the end of the input
  const StaticMap& staticMap() const;
  LioMemory memory() const;  // of the estimator's, or the given-pose mapping's, maps
  Source source() const { return source_; }

 private:
  Source source_;
  std::optional<PoseTrack> track_;
  std::unique_ptr<Lio> lio_;
  std::unique_ptr<PosedMapping> posed_;
  std::vector<ScanResult> ready_;
};

}  // namespace stlio::run
