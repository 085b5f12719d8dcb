#include "record.hpp"

#include <chrono>
#include <csignal>
#include <ctime>
#include <deque>
#include <fstream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "map_follower.hpp"
#include "ros2_definitions.hpp"
#include "stlio/dds/cdr.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/points_endpoints.hpp"
#include "stlio/dds/scan_facts.hpp"
#include "stlio/io/ros2_bag.hpp"
#include "stlio/run/label_cloud.hpp"
#include "stlio/run/odometry_output.hpp"
#include "stlio/run/output_folder.hpp"
#include "stlio/run/run_summary.hpp"
#include "stlio/run/scan_outputs.hpp"

namespace stlio::record {
namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kNotDecoded = "not decoded: ";

// Pose, velocity and covariance of a result from its odometry (the inverse of run::toOdometry).
void restorePose(const io::OdometryMessage& odom, ScanResult& r) {
  r.world_T_body.setIdentity();
  r.world_T_body.linear() = odom.orientation.normalized().toRotationMatrix();
  r.world_T_body.translation() = odom.position;
  r.velocity = r.world_T_body.rotation() * odom.linear_velocity;
  r.angular_velocity = odom.angular_velocity;
  r.pose_cov = run::corePoseCovariance(odom.pose_covariance);
}

class Recorder {
 public:
  Recorder(const RecordOptions& o)
      : options_(o),
        participant_(o.domain),
        // RELIABLE with a deep history: a recorder must not lose the clouds it labels.
        points_(participant_, o.points_topic, dds::reliableQos(200),
                dds::parsePointsType(o.points_type)),
        labels_(participant_, o.labels_topic, dds::reliableQos(100)),
        odometry_(participant_, o.odometry_topic, dds::reliableQos(100)),
        deltas_(participant_, o.map_delta_topic, dds::latchedQos(1000)),
        snapshots_(participant_, o.map_snapshot_topic, dds::latchedQos(1)),
        status_(participant_, o.status_topic, dds::reliableQos(10)) {
    summary_.bag = "dds domain " + std::to_string(o.domain) + ", " + o.points_topic;
    summary_.input_kind = "dds";
    summary_.config_path = o.config_path;
    if (!o.config_path.empty()) summary_.config = run::loadRunConfig(o.config_path);
    summary_.topics.points = o.points_topic;
  }

  RecordCounts run() {
    run::OutputFolder folder(options_.out_dir);
    run::ScanOutputs outputs(folder, summary_.config.output, summary_);
    if (options_.mcap) {
      mcap_ = std::make_unique<io::McapWriter>(folder.partPath("outputs.mcap"));
      mcap_labels_ = mcap_->addChannel(run::kLabelsTopic, "sensor_msgs/msg/PointCloud2",
                                       pointCloud2Definition());
      mcap_odometry_ =
          mcap_->addChannel(run::kOdometryTopic, "nav_msgs/msg/Odometry", odometryDefinition());
    }
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    const timespec tick{0, 5000000};
    auto last_message = Clock::now();
    bool stopping = false;
    for (;;) {
      if (sigtimedwait(&signals, nullptr, &tick) > 0) break;
      const bool got = poll(outputs, stopping);
      if (got) last_message = Clock::now();
      // The daemon's last status follows its last scan, but other topics may still be in
      // flight (a large labels sample repaired by RELIABLE): stop once all has been quiet.
      if (stopping && Clock::now() - last_message > std::chrono::milliseconds(500)) break;
      if (restarted_) break;
      if (options_.idle_timeout > 0 && seen_any_ &&
          Clock::now() - last_message > std::chrono::duration<double>(options_.idle_timeout))
        break;
    }
    poll(outputs, stopping);
    counts_.inputs_missing += waiting_.size();
    outputs.finish();
    if (mcap_) mcap_->close();
    outputs.writeStaticMap(map_.snapshot(), 0);
    counts_.map_synchronised = map_.synchronised();
    counts_.snapshots = map_.snapshotsUsed();
    for (const std::string& p : outputs.problems()) summary_.warnings.push_back(p);
    summariseLive();
    if (!options_.stats_path.empty()) writeStats();
    if (summary_.scans_with_pose == 0) summary_.error = "no odometry was recorded";
    std::ofstream json(folder.partPath("summary.json"), std::ios::trunc);
    json << run::summaryJson(summary_);
    json.close();
    folder.commit();
    return counts_;
  }

 private:
  bool poll(run::ScanOutputs& outputs, bool& stopping) {
    bool got = false;
    for (io::PointCloud2Message& m : points_.takeClouds()) {
      got = true;
      inputs_[m.header.stamp_ns] = run::labelCloudFrom(m);
    }
    for (io::LivoxCustomMessage& m : points_.takeLivox()) {
      got = true;
      inputs_[m.header.stamp_ns] = run::labelCloudFrom(m);
    }
    for (io::OdometryMessage& m : odometry_.take()) {
      got = true;
      ++counts_.odometry;
      odometry_by_stamp_[m.header.stamp_ns] = m;
    }
    for (dds::MapDeltaMessage& m : deltas_.take()) {
      got = true;
      ++counts_.deltas;
      map_.addDelta(m.delta);
      deltas_by_stamp_[m.header.stamp_ns] = std::move(m.delta);
    }
    for (dds::MapSnapshotMessage& m : snapshots_.take()) {
      got = true;
      map_.addSnapshot(m.snapshot);
    }
    for (dds::ScanLabelsMessage& m : labels_.take()) {
      got = true;
      // scan_index going back: another daemon instance (a restart) began a new run, whose map
      // and trajectory do not continue this one's. The recording ends with what it has.
      const uint64_t last =
          waiting_.empty() ? (have_index_ ? next_index_ - 1 : 0) : waiting_.back().scan_index;
      if ((have_index_ || !waiting_.empty()) && m.scan_index < last) {
        restarted_ = true;
        summary_.warnings.push_back(
            "the daemon restarted during the recording (scan_index went from " +
            std::to_string(last) + " to " + std::to_string(m.scan_index) +
            "): the folder holds the run before the restart");
        break;
      }
      waiting_.push_back(std::move(m));
    }
    for (dds::StatusMessage& s : status_.take()) {
      if (s.state == "stopping") stopping = true;
      last_status_ = std::move(s);
      ++status_messages_;
    }
    if (got) seen_any_ = true;
    while (!waiting_.empty()) {
      if (writeScan(outputs, waiting_.front())) {
        waiting_.pop_front();
      } else if (partsLost(waiting_.front())) {
        ++counts_.inputs_missing;  // e.g. recording started mid-run: the rest is still written
        noteIndex(waiting_.front().scan_index);
        waiting_.pop_front();
      } else {
        break;
      }
    }
    return got;
  }

  // Counts the scans the daemon dropped (jumps of scan_index).
  void noteIndex(uint64_t index) {
    if (have_index_ && index > next_index_) counts_.gaps += index - next_index_;
    have_index_ = true;
    next_index_ = index + 1;
  }

  // A part of the scan will never come: every topic is ordered, and a later sample of the topic
  // that lacks it is already here.
  bool partsLost(const dds::ScanLabelsMessage& labels) const {
    const int64_t stamp = labels.header.stamp_ns;
    const bool input_lost =
        inputs_.count(stamp) == 0 && !inputs_.empty() && inputs_.rbegin()->first > stamp;
    if (input_lost || !labels.has_pose) return input_lost;
    const int64_t pose_ns = run::secondsToNs(labels.facts.pose_time);
    const bool odometry_lost = odometry_by_stamp_.count(pose_ns) == 0 &&
                               !odometry_by_stamp_.empty() &&
                               odometry_by_stamp_.rbegin()->first > pose_ns;
    const bool delta_lost = deltas_by_stamp_.count(pose_ns) == 0 && !deltas_by_stamp_.empty() &&
                            deltas_by_stamp_.rbegin()->first > pose_ns;
    return odometry_lost || delta_lost;
  }

  // False while a part of the scan is still on its way.
  bool writeScan(run::ScanOutputs& outputs, const dds::ScanLabelsMessage& labels) {
    const int64_t stamp = labels.header.stamp_ns;
    auto input = inputs_.find(stamp);
    if (input == inputs_.end()) return false;
    ScanResult r;
    r.header_stamp_ns = stamp;
    r.has_pose = labels.has_pose;
    r.state = dds::lioState(labels.state);
    r.labels = labels.labels;
    dds::restoreFacts(labels.facts, r);
    io::OdometryMessage odometry;
    if (r.has_pose) {
      const int64_t pose_ns = run::secondsToNs(labels.facts.pose_time);
      auto odom = odometry_by_stamp_.find(pose_ns);
      auto delta = deltas_by_stamp_.find(pose_ns);
      if (odom == odometry_by_stamp_.end() || delta == deltas_by_stamp_.end()) return false;
      // Joined after the first delta: the folder's deltas check starts from the map snapshot.
      if (!replica_started_ && delta->second.version > 1) {
        // Wait until the map holds this scan's delta (older deltas or a snapshot still coming).
        if (!map_.synchronised() || map_.version() < delta->second.version) return false;
        outputs.startReplicaFrom(map_.snapshot());
      }
      replica_started_ = true;
      odometry = std::move(odom->second);
      restorePose(odometry, r);
      r.map_delta = std::move(delta->second);
      odometry_by_stamp_.erase(odom);
      deltas_by_stamp_.erase(delta);
    }
    if (r.has_pose) {
      latencies_.push_back(labels.facts.latency_ms);
      pose_times_.push_back(labels.facts.pose_time);
    }
    noteIndex(labels.scan_index);
    ++summary_.scans_in;
    const bool decoded = labels.facts.message.rfind(kNotDecoded, 0) != 0;
    if (!decoded) ++summary_.decode_errors;
    if (mcap_) {
      // The same messages as outputs.bag, as ROS 2 CDR: the labels cloud and the odometry.
      io::PointCloud2Message cloud = input->second;
      if (decoded) run::setLabels(cloud, r.labels);
      mcap_->write(mcap_labels_, stamp, dds::encodeCdr(cloud));
      if (r.has_pose)
        mcap_->write(mcap_odometry_, odometry.header.stamp_ns, dds::encodeCdr(odometry));
    }
    outputs.addInput(std::move(input->second), decoded);
    inputs_.erase(input);
    if (decoded) outputs.addResult(r, r.has_pose ? &odometry : nullptr);
    ++counts_.scans;
    // Inputs older than this scan never got labels (dropped by the daemon): forget them.
    inputs_.erase(inputs_.begin(), inputs_.lower_bound(stamp));
    return true;
  }

  void summariseLive() {
    counts_.daemon_dropped = last_status_.scans_dropped;
    counts_.daemon_rejected = last_status_.scans_rejected;
    counts_.latency_p50_ms = run::percentile(latencies_, 50);
    counts_.latency_p99_ms = run::percentile(latencies_, 99);
    counts_.latency_max_ms = run::percentile(latencies_, 100);
    for (size_t i = 1; i < pose_times_.size(); ++i)
      counts_.odometry_max_gap_s =
          std::max(counts_.odometry_max_gap_s, pose_times_[i] - pose_times_[i - 1]);
  }

  void writeStats() const {
    nlohmann::ordered_json j;
    j["scans"] = counts_.scans;
    j["odometry"] = counts_.odometry;
    j["scan_index_gaps"] = counts_.gaps;
    j["inputs_missing"] = counts_.inputs_missing;
    j["map_synchronised"] = counts_.map_synchronised;
    j["latency_ms"] = {{"what", "cloud arrival at the daemon -> odometry publication"},
                       {"count", latencies_.size()},
                       {"p50", counts_.latency_p50_ms},
                       {"p99", counts_.latency_p99_ms},
                       {"max", counts_.latency_max_ms}};
    j["odometry_max_gap_s"] = counts_.odometry_max_gap_s;
    nlohmann::ordered_json series = nlohmann::ordered_json::array();
    for (size_t i = 0; i < latencies_.size(); ++i)
      series.push_back({pose_times_[i], latencies_[i]});
    j["latency_per_scan"] = {{"columns", {"pose_time_s", "latency_ms"}}, {"rows", series}};
    const dds::StatusMessage& s = last_status_;
    nlohmann::ordered_json status = {{"messages", status_messages_},
                                     {"state", s.state},
                                     {"message", s.message},
                                     {"scans_received", s.scans_received},
                                     {"scans_processed", s.scans_processed},
                                     {"scans_dropped", s.scans_dropped},
                                     {"scans_rejected", s.scans_rejected},
                                     {"imu_received", s.imu_received},
                                     {"imu_rejected", s.imu_rejected},
                                     {"queue_overflows", s.queue_overflows}};
    nlohmann::ordered_json memory = nlohmann::ordered_json::object();
    for (const dds::MemoryUse& u : s.memory) memory[u.component] = u.bytes;
    status["memory_bytes"] = memory;
    j["daemon_status"] = status;
    std::ofstream out(options_.stats_path, std::ios::trunc);
    out << j.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write '" + options_.stats_path + "'");
  }

  const RecordOptions& options_;
  dds::Participant participant_;
  dds::PointsReader points_;
  dds::Reader<dds::ScanLabelsMessage> labels_;
  dds::Reader<io::OdometryMessage> odometry_;
  dds::Reader<dds::MapDeltaMessage> deltas_;
  dds::Reader<dds::MapSnapshotMessage> snapshots_;
  dds::Reader<dds::StatusMessage> status_;
  run::RunSummary summary_;
  std::map<int64_t, io::PointCloud2Message> inputs_;  // label clouds by input stamp
  std::map<int64_t, io::OdometryMessage> odometry_by_stamp_;
  std::map<int64_t, MapDelta> deltas_by_stamp_;
  std::deque<dds::ScanLabelsMessage> waiting_;
  MapFollower map_;
  RecordCounts counts_;
  dds::StatusMessage last_status_;
  std::unique_ptr<io::McapWriter> mcap_;
  uint16_t mcap_labels_ = 0, mcap_odometry_ = 0;
  uint64_t status_messages_ = 0;
  std::vector<double> latencies_, pose_times_;
  bool seen_any_ = false, have_index_ = false, replica_started_ = false, restarted_ = false;
  uint64_t next_index_ = 0;
};

}  // namespace

RecordCounts record(const RecordOptions& options) {
  Recorder recorder(options);
  return recorder.run();
}

}  // namespace stlio::record
