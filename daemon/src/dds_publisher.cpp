#include "stlio/daemon/dds_publisher.hpp"

#include "map_snapshots.hpp"
#include "process_memory.hpp"
#include "stlio/dds/dds_error.hpp"
#include "stlio/dds/scan_facts.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/odometry_output.hpp"
#include "stlio/run/output_folder.hpp"
#include "stlio/run/scan_outputs.hpp"

namespace stlio::daemon {
namespace {

double msSince(SteadyTime t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

DdsPublisher::DdsPublisher(const dds::Participant& participant, const DaemonConfig& config)
    : frames_(config.sensor.output),
      odometry_(participant, config.dds.topics.odometry, dds::reliableQos(10)),
      labels_(participant, config.dds.topics.labels, dds::reliableQos(10)),
      deltas_(participant, config.dds.topics.map_delta, dds::latchedQos(config.delta_history)),
      snapshots_(participant, config.dds.topics.map_snapshot, dds::latchedQos(1)),
      status_(participant, config.dds.topics.status, dds::reliableQos(5)),
      map_(std::make_unique<MapSnapshots>(
          snapshots_, config.snapshot_period,
          config.memory_release_period.value_or(trimPeriodSeconds()))) {
  if (config.state_dir.empty()) return;
  state_ = std::make_unique<run::OutputFolder>(config.state_dir);
  trajectory_ = std::make_unique<io::TumWriter>(state_->partPath("trajectory.tum"));
}

DdsPublisher::~DdsPublisher() = default;

template <class W, class M>
void DdsPublisher::tryWrite(W& writer, const M& message) {
  try {
    writer.write(message);
  } catch (const dds::DdsError& e) {
    ++write_failures_;  // a subscriber too slow for RELIABLE: reported on status, not fatal
    last_write_error_ = e.what();
  }
}

void DdsPublisher::onPose(const PoseOutput& pose, SteadyTime) {
  tryWrite(odometry_, run::toOdometry(pose.partial, frames_));
}

void DdsPublisher::onScan(const ScanOutput& out, SteadyTime) {
  dds::ScanLabelsMessage labels;
  labels.header = out.header;
  labels.scan_index = out.scan_index;
  labels.facts.decode_ms = out.decode_ms;
  if (out.result) {
    const ScanResult& r = *out.result;
    labels.state = dds::trackingState(r.state);
    labels.has_pose = r.has_pose;
    labels.facts = dds::factsOf(r);
    labels.facts.decode_ms = out.decode_ms;
    labels.labels = r.labels;
    if (r.has_pose) {
      const io::OdometryMessage odom = run::toOdometry(r, frames_);
      if (out.pose_sent) {
        labels.facts.latency_ms = out.pose_latency_ms;
      } else {  // the estimator did not announce this pose early: the odometry goes now
        tryWrite(odometry_, odom);
        labels.facts.latency_ms = msSince(out.arrival);
      }
      dds::MapDeltaMessage delta;
      delta.header = {odom.header.stamp_ns, frames_.odom_frame};
      delta.delta = r.map_delta;
      tryWrite(deltas_, delta);
      map_->add(delta, r.time);
      if (trajectory_) {
        try {
          trajectory_->append(run::toStampedPose(r));
          trajectory_->flush();  // one write a scan: a daemon killed leaves every pose sent
        } catch (const std::exception& e) {  // a full disk: counted on status, the run goes on
          ++write_failures_;
          last_write_error_ = e.what();
        }
      }
    }
  } else {
    labels.facts.message = out.decode_error.empty() ? "no result from the estimator"
                                                    : "not decoded: " + out.decode_error;
  }
  // Labels of the wrong length (a core bug) or of an unprocessed scan: every point FILTERED.
  if (labels.labels.size() != out.input_points) labels.labels.assign(out.input_points, kFiltered);
  if (!labels.has_pose) labels.facts.latency_ms = msSince(out.arrival);
  tryWrite(labels_, labels);
}

void DdsPublisher::onStatus(const dds::StatusMessage& status) {
  dds::StatusMessage s = status;
  if (write_failures_ > 0 && s.message.empty())
    s.message = std::to_string(write_failures_) + " writes failed; last: " + last_write_error_;
  if (const std::string problem = map_->problem(); !problem.empty()) s.message = problem;
  s.memory.push_back({"static_map_copy", map_->replicaBytes()});
  tryWrite(status_, s);
}

void DdsPublisher::onMapCopy(MapCopy&& copy) { map_->addCopy(std::move(copy)); }

uint64_t DdsPublisher::mapCopyRequests() const { return map_->copyRequests(); }

uint64_t DdsPublisher::snapshotsPublished() const { return map_->snapshotsPublished(); }

uint64_t DdsPublisher::mapCopyBytes() const { return map_->replicaBytes(); }

void DdsPublisher::writeStateFiles() {
  map_->stop();
  if (!state_) return;
  run::writeMapPcd(state_->partPath("static_map.pcd"), map_->map());
  trajectory_->close();
  state_->commit();
}

}  // namespace stlio::daemon
