#include "stlio/run/scan_outputs.hpp"

#include <algorithm>

#include "stlio/io/pcd.hpp"
#include "stlio/run/label_cloud.hpp"
#include "stlio/run/odometry_output.hpp"

namespace stlio::run {

ScanOutputs::ScanOutputs(OutputFolder& folder, const OutputConfig& frames, RunSummary& summary)
    : frames_(frames),
      summary_(summary),
      bag_(folder.partPath("outputs.bag")),
      timing_(folder.partPath("timing.csv")),
      trajectory_path_(folder.partPath("trajectory.tum")),
      map_path_(folder.partPath("static_map.pcd")) {}

void ScanOutputs::addInput(io::PointCloud2Message label_cloud, bool decoded) {
  pending_.push_back({std::move(label_cloud), decoded});
  flushUndecodedFront();
}

void ScanOutputs::writeLabels(const io::PointCloud2Message& cloud) {
  const uint32_t n = labelPointCount(cloud);
  for (uint32_t i = 0; i < n; ++i) {
    const uint8_t label = cloud.data[size_t{i} * kLabelPointStep + kLabelOffset];
    ++summary_.label_counts[std::min<uint8_t>(label, kFiltered)];
  }
  // Receive time = the input's stamp: the labels describe the input scan.
  bag_.write(kLabelsTopic, cloud.header.stamp_ns, cloud);
}

void ScanOutputs::writeUnprocessed(const Pending& pending) {
  writeLabels(pending.cloud);  // its labels are all still FILTERED
  timing_.addUnprocessed(pending.cloud.header.stamp_ns, labelPointCount(pending.cloud),
                         pending.decoded ? "no_result" : "decode_error");
}

void ScanOutputs::flushUndecodedFront() {
  while (!pending_.empty() && !pending_.front().decoded) {
    writeUnprocessed(pending_.front());
    pending_.pop_front();
  }
}

void ScanOutputs::addResult(const ScanResult& result, const io::OdometryMessage* odometry) {
  // Results come in input order; an input without its result would be a core bug, reported and
  // written unlabelled rather than mislabelled with another scan's labels.
  while (!pending_.empty() && pending_.front().decoded &&
         pending_.front().cloud.header.stamp_ns != result.header_stamp_ns) {
    problems_.push_back("no estimator result for the scan stamped " +
                        formatStamp(pending_.front().cloud.header.stamp_ns));
    writeUnprocessed(pending_.front());
    pending_.pop_front();
    flushUndecodedFront();
  }
  if (pending_.empty()) {
    problems_.push_back("estimator result for an unknown scan stamped " +
                        formatStamp(result.header_stamp_ns));
    return;
  }
  Pending scan = std::move(pending_.front());
  pending_.pop_front();

  ++summary_.scans_processed;
  summary_.final_state = result.state;
  ++summary_.state_counts.at(static_cast<size_t>(result.state));
  if (!result.message.empty()) summary_.last_message = result.message;
  summary_.stages.add(result.times);
  if (!setLabels(scan.cloud, result.labels)) ++summary_.label_count_mismatches;
  writeLabels(scan.cloud);
  timing_.add(result, labelPointCount(scan.cloud));
  if (result.has_pose) {
    ++summary_.scans_with_pose;
    const io::OdometryMessage odom = odometry ? *odometry : toOdometry(result, frames_);
    bag_.write(kOdometryTopic, odom.header.stamp_ns, odom);
    io::StampedPose pose = toStampedPose(result);
    if (odometry) {
      pose.position = odometry->position;
      pose.orientation = odometry->orientation;
    }
    poses_.push_back(pose);
    applyDelta(result.map_delta);
  } else {
    ++summary_.scans_without_pose;
  }
  flushUndecodedFront();
}

void ScanOutputs::applyDelta(const MapDelta& delta) {
  StaticMapSummary& m = summary_.static_map;
  m.added_points += delta.added.size();
  m.removed_regions += delta.removed.size();
  if (replica_broken_) return;
  if (replica_seeded_ && delta.version <= replica_.version()) return;  // in the snapshot already
  try {
    replica_.apply(delta);
    ++m.deltas;
  } catch (const std::runtime_error& e) {
    replica_broken_ = true;  // a core bug: reported, the saved map is still the core's
    problems_.push_back(std::string("static map deltas do not chain: ") + e.what());
  }
}

void ScanOutputs::startReplicaFrom(const MapSnapshot& snapshot) {
  replica_.reset(snapshot);
  replica_seeded_ = true;
}

void ScanOutputs::writeStaticMap(const StaticMap& map) {
  writeStaticMap(map.snapshot(), map.refusedPoints());
  summary_.static_map.crowded_points = map.crowdedPoints();
  summary_.static_map.full_region_points = map.fullRegionPoints();
}

void writeMapPcd(const std::string& path, const MapSnapshot& map) {
  std::vector<io::PcdPoint> points(map.points.size());
  for (size_t i = 0; i < points.size(); ++i)
    points[i] = {map.points[i].x(), map.points[i].y(), map.points[i].z(), 0.f};
  io::writePcd(path, points);
}

void ScanOutputs::writeStaticMap(const MapSnapshot& saved, size_t refused_points) {
  writeMapPcd(map_path_, saved);
  StaticMapSummary& m = summary_.static_map;
  m.written = true;
  m.points = saved.points.size();
  m.version = saved.version;
  m.refused_points = refused_points;
  summary_.replica_memory = replica_.memoryBytes();
  const MapSnapshot rebuilt = replica_.snapshot();
  m.replica_identical = !replica_broken_ && rebuilt.version == saved.version &&
                        rebuilt.resolution == saved.resolution &&
                        rebuilt.removal_voxel == saved.removal_voxel &&
                        rebuilt.points == saved.points;
  if (!m.replica_identical)
    problems_.push_back("the static map rebuilt from the deltas differs from the saved one (" +
                        std::to_string(rebuilt.points.size()) + " vs " +
                        std::to_string(saved.points.size()) + " points, version " +
                        std::to_string(rebuilt.version) + " vs " + std::to_string(saved.version) +
                        ")");
}

void ScanOutputs::finish() {
  while (!pending_.empty()) {
    if (pending_.front().decoded)
      problems_.push_back("no estimator result for the scan stamped " +
                          formatStamp(pending_.front().cloud.header.stamp_ns));
    writeUnprocessed(pending_.front());
    pending_.pop_front();
  }
  bag_.close();
  timing_.close();
  io::writeTum(trajectory_path_, poses_);
}

}  // namespace stlio::run
