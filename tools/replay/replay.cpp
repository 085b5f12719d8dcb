#include "replay.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <limits>
#include <thread>

#include "recording.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/points_endpoints.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/run/progress_bar.hpp"
#include "stlio/run/topic_selection.hpp"

namespace stlio::replay {
namespace {

using Clock = std::chrono::steady_clock;

struct TimedImu {
  int64_t receive_ns;
  io::ImuMessage message;
};

class Replayer {
 public:
  Replayer(const ReplayOptions& o, dds::PointsType points_type)
      : options_(o),
        participant_(o.domain),
        imu_(participant_, o.imu_out, qos(o)),
        points_(participant_, o.points_out, qos(o), points_type),
        labels_(participant_, o.labels_topic, dds::reliableQos(100),
                [this](dds::ScanLabelsMessage&& m) { onAck(m.header.stamp_ns); }) {}

  ReplayCounts run(const Recording& recording, const run::SelectedTopics& topics) {
    const auto wall_start = Clock::now();
    recording.readImu(topics.imu, [&](int64_t receive_ns, const io::ImuMessage& m) {
      if (first_ns_ == kUnset) first_ns_ = receive_ns;
      imu_queue_.push_back({receive_ns, m});
    });
    waitForSubscribers();
    run::ProgressBar progress(options_.progress ? stderr : nullptr, topics.points_messages);
    auto cloud = [&](int64_t receive_ns, const auto& m) {
      if (!inWindow(receive_ns)) return;
      onCloud(receive_ns, m);
      progress.update(++clouds_seen_, counts_.clouds);
    };
    recording.readClouds(topics.points, cloud, cloud);
    publishImuUntil(std::numeric_limits<int64_t>::max());
    if (options_.rate <= 0) waitForAcks(0);
    progress.finish();
    counts_.acknowledged = acknowledged_;
    counts_.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
    return counts_;
  }

 private:
  static dds::TopicQos qos(const ReplayOptions& o) {
    // Deep history: a flow-controlled replay writes bursts of IMU ahead of the clouds.
    return o.reliable ? dds::reliableQos(1000) : dds::sensorDataQos();
  }

  // Within --start / --duration of the recording's first message (the earliest seen so far).
  bool inWindow(int64_t receive_ns) {
    if (first_ns_ == kUnset || receive_ns < first_ns_) first_ns_ = receive_ns;
    const double t = (receive_ns - first_ns_) * 1e-9;
    return t >= options_.start &&
           (options_.duration < 0 || t <= options_.start + options_.duration);
  }

  void waitForSubscribers() {
    const auto end = Clock::now() + std::chrono::duration<double>(options_.wait_for_subscribers);
    auto ready = [&] {
      return points_.matchedReaders() > 0 && imu_.matchedReaders() > 0 &&
             (options_.rate > 0 || labels_.matchedWriters() > 0);
    };
    while (!ready() && Clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!ready() && options_.log)
      *options_.log << "stlio-replay: warning: no daemon matched on " << options_.points_out
                    << " within " << options_.wait_for_subscribers << " s; publishing anyway\n";
    // Discovery of the remaining endpoints of the daemon settles within a few ms on loopback.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  void paceTo(int64_t receive_ns) {
    if (options_.rate <= 0) return;
    if (pace_origin_ns_ == kUnset) {
      pace_origin_ns_ = receive_ns;
      pace_wall_ = Clock::now();
    }
    const double bag_s = (receive_ns - pace_origin_ns_) * 1e-9 / options_.rate;
    std::this_thread::sleep_until(pace_wall_ + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(bag_s)));
  }

  void publishImuUntil(int64_t receive_ns) {
    while (!imu_queue_.empty() && imu_queue_.front().receive_ns <= receive_ns) {
      const TimedImu& m = imu_queue_.front();
      if (inWindow(m.receive_ns)) {
        paceTo(m.receive_ns);
        imu_.write(m.message);
        ++counts_.imu;
      }
      imu_queue_.pop_front();
    }
  }

  template <class Cloud>
  void onCloud(int64_t receive_ns, const Cloud& m) {
    if (options_.rate > 0) {
      publishImuUntil(receive_ns);
      paceTo(receive_ns);
    } else {
      waitForAcks(options_.window - 1);
      publishImuUntil(receive_ns + static_cast<int64_t>(options_.imu_lead * 1e9));
    }
    points_.write(m);
    in_flight_.push_back(m.header.stamp_ns);
    ++counts_.clouds;
  }

  // Cyclone's thread. A scan is acknowledged by its labels or by those of any later scan (one
  // the daemon dropped never gets its own), so the newest acknowledged stamp is all we keep.
  void onAck(int64_t stamp_ns) {
    ++acknowledged_;
    int64_t seen = newest_ack_ns_.load();
    while (stamp_ns > seen && !newest_ack_ns_.compare_exchange_weak(seen, stamp_ns)) {
    }
  }

  size_t unacknowledged() {
    const int64_t newest = newest_ack_ns_.load();
    while (!in_flight_.empty() && in_flight_.front() <= newest) in_flight_.pop_front();
    return in_flight_.size();
  }

  // Until at most `in_flight` published scans are unacknowledged. While none comes, the IMU is
  // pushed further ahead in steps (the estimator may need more of it, e.g. to initialise); only
  // when all of it is out and still nothing comes for `ack_timeout` is the oldest scan given up,
  // and after kMaxTimeouts of those in a row the replay stops: the daemon is gone.
  void waitForAcks(int in_flight) {
    const auto step = std::chrono::milliseconds(20);
    auto last_progress = Clock::now();
    auto last_push = last_progress;
    size_t seen = unacknowledged();
    while (unacknowledged() > static_cast<size_t>(std::max(in_flight, 0))) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      const auto now = Clock::now();
      if (const size_t left = unacknowledged(); left != seen) {
        seen = left;
        last_progress = last_push = now;
        consecutive_timeouts_ = 0;
      } else if (!imu_queue_.empty() && now - last_push > step) {
        publishImuUntil(imu_queue_.front().receive_ns + kImuStepNs);
        last_push = now;
      } else if (imu_queue_.empty() &&
                 now - last_progress > std::chrono::duration<double>(options_.ack_timeout)) {
        ++counts_.ack_timeouts;
        if (++consecutive_timeouts_ >= kMaxTimeouts)
          throw std::runtime_error("the daemon stopped acknowledging scans (" +
                                   std::to_string(kMaxTimeouts) + " waits of " +
                                   std::to_string(options_.ack_timeout) + " s in a row)");
        if (options_.log)
          *options_.log << "stlio-replay: warning: no acknowledgement for " << options_.ack_timeout
                        << " s (scan " << counts_.clouds << "); going on\n";
        in_flight_.pop_front();  // given up
        seen = in_flight_.size();
        last_progress = now;
      }
    }
  }

  static constexpr int kMaxTimeouts = 3;
  static constexpr int64_t kImuStepNs = 100000000;  // 0.1 s of IMU per push while waiting
  static constexpr int64_t kUnset = std::numeric_limits<int64_t>::min();
  const ReplayOptions& options_;
  dds::Participant participant_;
  dds::Writer<io::ImuMessage> imu_;
  dds::PointsWriter points_;
  std::atomic<uint64_t> acknowledged_{0};
  std::atomic<int64_t> newest_ack_ns_{std::numeric_limits<int64_t>::min()};
  std::deque<int64_t> in_flight_;  // stamps of the published scans not yet acknowledged
  int consecutive_timeouts_ = 0;
  dds::Reader<dds::ScanLabelsMessage> labels_;
  std::deque<TimedImu> imu_queue_;
  int64_t first_ns_ = kUnset, pace_origin_ns_ = kUnset;
  Clock::time_point pace_wall_;
  uint64_t clouds_seen_ = 0;
  ReplayCounts counts_;
};

}  // namespace

ReplayCounts replayBag(const ReplayOptions& options) {
  const std::unique_ptr<Recording> recording = Recording::open(options.bag);
  const run::SelectedTopics topics =
      run::selectTopics(recording->topics(), options.imu_topic, options.points_topic);
  dds::PointsType type = dds::PointsType::kPointCloud2;
  if (topics.points_kind == run::CloudKind::kLivoxCustom) {
    // ROS 2 names the CustomMsg by driver: livox_ros_driver2 keeps its name, the ROS 1
    // livox_ros_driver's sensors (Avia...) have livox_ros2_driver, whose type is livox_interfaces.
    type = !options.livox_type.empty() ? dds::parsePointsType(options.livox_type)
           : topics.points_datatype.rfind("livox_ros_driver2/", 0) == 0
               ? dds::PointsType::kLivoxDriver2
               : dds::PointsType::kLivoxInterfaces;
    if (type == dds::PointsType::kPointCloud2)
      throw std::runtime_error("--livox-type must name a Livox type for " + topics.points);
  }
  if (options.log)
    *options.log << "stlio-replay: " << recording->kind() << ", " << topics.points << " ("
                 << topics.points_datatype << ") -> " << options.points_out << " as "
                 << dds::toString(type) << '\n';
  Replayer replayer(options, type);
  return replayer.run(*recording, topics);
}

}  // namespace stlio::replay
