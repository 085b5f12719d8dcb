#pragma once
// The pipeline's sink on DDS: per scan, odometry (when there is a pose), then the map delta, then
// the labels (last, so that a subscriber holding the labels of a scan already has the rest);
// full static-map snapshots for snapshot readers, when one joins and every `snapshot_period`
// (built on a thread of its own, from a copy of the map that follows the deltas, held while
// snapshot readers are about; map_snapshots.hpp), and status as the pipeline reports it.
// With a state folder it writes the trajectory there as the poses come (trajectory.tum.part),
// and the estimator's final map at shutdown, when both files get their names.
#include <memory>
#include <string>

#include "stlio/daemon/daemon_config.hpp"
#include "stlio/daemon/pipeline.hpp"
#include "stlio/dds/endpoint.hpp"

namespace stlio::io {
class TumWriter;
}  // namespace stlio::io
namespace stlio::run {
class OutputFolder;
}  // namespace stlio::run

namespace stlio::daemon {

class MapSnapshots;

class DdsPublisher : public ScanSink {
 public:
  // Throws run::OutputError naming the state folder (config.state_dir) when files cannot be
  // made in it: stliod stops before it takes any input.
  DdsPublisher(const dds::Participant& participant, const DaemonConfig& config);
  ~DdsPublisher() override;

  void onPose(const PoseOutput& pose, SteadyTime now) override;  // the odometry, at once
  void onScan(const ScanOutput& output, SteadyTime now) override;
  void onStatus(const dds::StatusMessage& status) override;
  void onMapCopy(MapCopy&& copy) override;
  uint64_t mapCopyRequests() const override;  // asked for by the snapshot thread

  // After the pipeline stopped, with a state folder: its files, as stlio-run writes its folder
  // (temporary names renamed once all are complete), so a reader never sees half a file. Throws
  // std::runtime_error naming the folder or file.
  void writeStateFiles();
  uint64_t writeFailures() const { return write_failures_; }
  uint64_t snapshotsPublished() const;
  uint64_t mapCopyBytes() const;  // the copy that follows the deltas; 0 while none is held
  const std::string& lastWriteError() const { return last_write_error_; }

 private:
  template <class W, class M>
  void tryWrite(W& writer, const M& message);

  run::OutputConfig frames_;
  dds::Writer<io::OdometryMessage> odometry_;
  dds::Writer<dds::ScanLabelsMessage> labels_;
  dds::Writer<dds::MapDeltaMessage> deltas_;
  dds::Writer<dds::MapSnapshotMessage> snapshots_;
  dds::Writer<dds::StatusMessage> status_;
  std::unique_ptr<MapSnapshots> map_;          // the map from the deltas, and its snapshots
  std::unique_ptr<run::OutputFolder> state_;   // none without a state folder
  std::unique_ptr<io::TumWriter> trajectory_;  // its trajectory.tum.part
  uint64_t write_failures_ = 0;
  std::string last_write_error_;
};

}  // namespace stlio::daemon
