#pragma once
// The pipeline's sink on DDS: per scan, odometry (when there is a pose), then the map delta, then
// the labels (last, so that a subscriber holding the labels of a scan already has the rest);
// every `snapshot_period` a full static-map snapshot, and status as the pipeline reports it.
// It keeps the map rebuilt from its own deltas (what every subscriber holds) and the
// trajectory, from which the state files are written at shutdown.
#include <string>
#include <vector>

#include "stlio/daemon/daemon_config.hpp"
#include "stlio/daemon/pipeline.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/io/tum.hpp"

namespace stlio::daemon {

class DdsPublisher : public ScanSink {
 public:
  DdsPublisher(const dds::Participant& participant, const DaemonConfig& config);

  void onScan(const ScanOutput& output, SteadyTime now) override;
  void onStatus(const dds::StatusMessage& status) override;

  // After the pipeline stopped: the state folder's files, each written to a temporary name and
  // renamed, so a reader never sees half a file. Throws std::runtime_error naming the file.
  void writeStateFiles(const std::string& dir) const;
  uint64_t writeFailures() const { return write_failures_; }
  const std::string& lastWriteError() const { return last_write_error_; }

 private:
  void publishSnapshot(const io::Header& header);
  template <class W, class M>
  void tryWrite(W& writer, const M& message);

  run::OutputConfig frames_;
  double snapshot_period_;
  dds::Writer<io::OdometryMessage> odometry_;
  dds::Writer<dds::ScanLabelsMessage> labels_;
  dds::Writer<dds::MapDeltaMessage> deltas_;
  dds::Writer<dds::MapSnapshotMessage> snapshots_;
  dds::Writer<dds::StatusMessage> status_;
  StaticMapReplica map_;
  bool map_broken_ = false;
  double last_snapshot_time_ = -1e300;  // pose time of the last snapshot
  std::vector<io::StampedPose> trajectory_;
  uint64_t write_failures_ = 0;
  std::string last_write_error_;
};

}  // namespace stlio::daemon
