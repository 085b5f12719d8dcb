#include "stlio/daemon/pipeline.hpp"

#include <readerwriterqueue/readerwriterqueue.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <thread>
#include <variant>

#include "latency_window.hpp"
#include "process_memory.hpp"
#include "stlio/dds/scan_facts.hpp"
#include "stlio/io/imu_convert.hpp"
#include "stlio/run/error_log.hpp"
#include "stlio/run/input_checks.hpp"
#include "stlio/run/label_cloud.hpp"

namespace stlio::daemon {
namespace {

using Clock = std::chrono::steady_clock;
using moodycamel::ReaderWriterQueue;
using Semaphore = moodycamel::spsc_sema::LightweightSemaphore;

double msBetween(SteadyTime a, SteadyTime b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct RawCloud {
  std::variant<io::PointCloud2Message, io::LivoxCustomMessage> message;
  SteadyTime arrival;
  uint64_t index = 0;
  int64_t newest_imu_ns = INT64_MIN;  // the newest IMU stamp when the cloud arrived
  const io::Header& header() const {
    return std::visit([](const auto& m) -> const io::Header& { return m.header; }, message);
  }
};

// What the estimator hands the publisher.
using Output = std::variant<PoseOutput, ScanOutput, MapCopy>;

struct DecodedScan {
  ScanOutput output;         // everything but the result
  std::optional<Scan> scan;  // empty: not decoded
};

}  // namespace

struct Pipeline::Impl {
  Impl(const PipelineConfig& c, ScanSink& s)
      : config(c),
        sink(s),
        imu_queue(c.imu_queue),
        cloud_queue(c.cloud_queue),
        scan_queue(c.scan_queue),
        output_queue(c.output_queue),
        status_period(c.status_period),
        max_lag(c.max_lag),
        issue_log(c.log),
        imu_checks(c.limits, c.lio.health.max_imu_gap, c.accel_unit, issue_log),
        cloud_checks(c.limits, issue_log) {
    for (auto& h : heartbeat_ns) h = nowNs();
    decode_thread = std::thread([this] { decodeLoop(); });
    estimate_thread = std::thread([this] { estimateLoop(); });
    publish_thread = std::thread([this] { publishLoop(); });
  }

  // --- decode stage
  void decodeLoop() {
    for (;;) {
      heartbeat_ns[0] = nowNs();
      RawCloud raw;
      if (cloud_queue.try_dequeue(raw)) {
        decodeOne(std::move(raw));
        continue;
      }
      if (!accepting && cloud_queue.size_approx() == 0) break;
      decode_wake.wait(100000);
    }
    decode_done = true;
    estimate_wake.signal();
  }

  void decodeOne(RawCloud raw) {
    DecodedScan d;
    const int64_t stamp_ns = raw.header().stamp_ns;
    d.output.header = raw.header();
    d.output.scan_index = raw.index;
    d.output.input_points =
        std::visit([](const auto& m) { return run::inputPointCount(m); }, raw.message);
    d.output.arrival = raw.arrival;
    std::optional<run::Refusal> refused =
        cloud_checks.beforeDecode(stamp_ns, d.output.input_points, raw.newest_imu_ns);
    if (!refused) {
      io::DecodeStats stats;
      try {
        if (const auto* cloud = std::get_if<io::PointCloud2Message>(&raw.message))
          d.scan = io::decodePointCloud2(*cloud, config.decode, &stats);
        else
          d.scan = io::decodeLivoxCustom(std::get<io::LivoxCustomMessage>(raw.message), &stats);
        cloud_checks.decoded(stamp_ns, *d.scan, stats);
      } catch (const io::DecodeError& e) {
        refused = cloud_checks.malformed(stamp_ns, e.what());
      }
    }
    if (refused) {
      d.scan.reset();
      d.output.decoded = false;
      d.output.decode_error = refused->what;
      ++scans_rejected;
    }
    d.output.decode_ms = msBetween(raw.arrival, Clock::now());
    // The hand-over to the estimator is full only when the estimator is stuck inside one scan
    // for several scan periods: drop newest, as there.
    if (!scan_queue.try_enqueue(std::move(d))) {
      ++scans_dropped;
      return;
    }
    estimate_wake.signal();
  }

  // --- estimate stage
  void estimateLoop() {
    Lio lio(config.lio);
    std::deque<ScanOutput> in_flight;  // accepted scans without their result yet, input order
    for (;;) {
      heartbeat_ns[1] = nowNs();
      const bool upstream_done = decode_done;  // read before draining: nothing comes after
      bool worked = takeInputs(lio, in_flight);
      // One scan at a time, taking new input in between: arrivals move into the estimator as
      // they come, so the drop decision sees the whole backlog.
      while (lio.ready()) {
        worked = true;
        attach(in_flight, lio.processNext(poseReady(in_flight)));
        heartbeat_ns[1] = nowNs();  // progress, not loop turns: overload is not a hang
        takeInputs(lio, in_flight);
        sampleMemory(lio, false);  // an estimator that is behind never idles
        serveMapCopy(lio);
      }
      emitUndecodedFront(in_flight);
      serveMapCopy(lio);
      if (upstream_done && !accepting && imu_queue.size_approx() == 0 &&
          scan_queue.size_approx() == 0)
        break;
      sampleMemory(lio, !worked);
      if (!worked) estimate_wake.wait(100000);
    }
    for (ScanResult& r : lio.flush(poseReady(in_flight))) attach(in_flight, std::move(r));
    sampleMemory(lio, true, true);
    while (!in_flight.empty()) {  // inputs the estimator never answered: a core bug, still out
      emit(std::move(in_flight.front()));
      in_flight.pop_front();
    }
    emit(MapCopy{lio.staticMap().unorderedCopy(), true});
    estimate_done = true;
    publish_wake.signal();
  }

  // The maps' heap, once a status period: walking them takes a millisecond or more, so it waits
  // for an idle moment unless it is ten periods overdue (an estimator that never idles).
  // `force`: now (the end of the run).
  void sampleMemory(const Lio& lio, bool idle, bool force = false) {
    const SteadyTime now = Clock::now();
    const double since = msBetween(last_memory_sample, now) * 1e-3;
    if (!force && (since < status_period || (!idle && since < 10 * status_period))) return;
    last_memory_sample = now;
    const LioMemory m = lio.memory();
    memory_long_term = m.long_term_map;
    memory_window = m.temporal_window;
    memory_static = m.static_map;
  }

  // A copy of the static map for each new request of the sink: a plain copy of its points (115 ms
  // at 3 M points here, right after a scan), asked for only when a reader of the whole map has
  // come and no copy is held.
  void serveMapCopy(const Lio& lio) {
    const uint64_t requests = sink.mapCopyRequests();
    if (requests == map_copies_served) return;
    map_copies_served = requests;
    emit(MapCopy{lio.staticMap().unorderedCopy(), false});
  }

  // Moves the queued IMU samples and scans into the estimator; true when there were any.
  bool takeInputs(Lio& lio, std::deque<ScanOutput>& in_flight) {
    bool any = false;
    io::ImuMessage imu;
    while (imu_queue.try_dequeue(imu)) {
      any = true;
      lio.addImu(io::toImuSample(imu, config.accel_unit));
    }
    DecodedScan d;
    while (scan_queue.try_dequeue(d)) {
      any = true;
      if (d.scan) {
        // Drop newest when the estimator lags more than max_lag behind the input (sensor time,
        // from the oldest scan it holds). Scans taken before the first pose wait for the IMU
        // initialisation window by design and then go through back to back: while one of them
        // is the oldest, the window is allowed on top. Undecodable scans are never dropped.
        if (const ScanOutput* oldest = oldestHeld(in_flight); oldest != nullptr) {
          const bool init_backlog = oldest->header.stamp_ns <= last_stamp_before_pose;
          const double allowance = max_lag + (init_backlog ? config.lio.init.window : 0.0);
          if ((d.output.header.stamp_ns - oldest->header.stamp_ns) * 1e-9 > allowance) {
            ++scans_dropped;
            continue;
          }
        }
        if (!pose_seen) last_stamp_before_pose = d.output.header.stamp_ns;
        lio.addScan(std::move(*d.scan));
      }
      in_flight.push_back(std::move(d.output));
    }
    return any;
  }

  static const ScanOutput* oldestHeld(const std::deque<ScanOutput>& in_flight) {
    for (const ScanOutput& o : in_flight) {
      if (o.decoded) return &o;
    }
    return nullptr;
  }

  // Hands a scan's pose to the publisher the moment the estimator has it.
  Lio::PoseReady poseReady(const std::deque<ScanOutput>& in_flight) {
    return [this, &in_flight](const ScanResult& partial) {
      for (const ScanOutput& o : in_flight) {
        if (!o.decoded || o.header.stamp_ns != partial.header_stamp_ns) continue;
        PoseOutput pose{o.header, o.arrival, partial};
        pose.partial.labels = {};  // the input's size, all FILTERED so far: not needed
        emit(std::move(pose));
        return;
      }
    };
  }

  void attach(std::deque<ScanOutput>& in_flight, ScanResult result) {
    if (result.has_pose) pose_seen = true;
    emitUndecodedFront(in_flight);
    while (!in_flight.empty() && in_flight.front().header.stamp_ns != result.header_stamp_ns) {
      emit(std::move(in_flight.front()));  // unanswered: published without a result
      in_flight.pop_front();
      emitUndecodedFront(in_flight);
    }
    if (in_flight.empty()) return;
    ScanOutput out = std::move(in_flight.front());
    in_flight.pop_front();
    out.result = std::move(result);
    emit(std::move(out));
    emitUndecodedFront(in_flight);
  }

  void emitUndecodedFront(std::deque<ScanOutput>& in_flight) {
    while (!in_flight.empty() && !in_flight.front().decoded) {
      emit(std::move(in_flight.front()));
      in_flight.pop_front();
    }
  }

  void emit(Output out) {
    // The publisher is never expected to lag 64 scans behind; if it does, outputs wait here
    // rather than being lost (the estimator's queue then fills and drops by policy).
    while (!output_queue.try_enqueue(std::move(out))) {
      heartbeat_ns[1] = nowNs();  // waiting for a slow publisher is not a hang
      publish_wake.signal();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    publish_wake.signal();
  }

  // --- publish stage
  void publishLoop() {
    SteadyTime next_status = Clock::now();
    for (;;) {
      heartbeat_ns[2] = nowNs();
      const bool upstream_done = estimate_done;
      Output out;
      while (output_queue.try_dequeue(out)) {
        if (PoseOutput* pose = std::get_if<PoseOutput>(&out))
          publishPose(*pose);
        else if (ScanOutput* scan = std::get_if<ScanOutput>(&out))
          publishOne(*scan);
        else
          sink.onMapCopy(std::get<MapCopy>(std::move(out)));
        heartbeat_ns[2] = nowNs();
      }
      const SteadyTime now = Clock::now();
      if (now >= next_status) {
        publishStatus(now);
        next_status = now + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(status_period.load()));
      }
      if (upstream_done && output_queue.size_approx() == 0) break;
      publish_wake.wait(50000);
    }
    publishStatus(Clock::now(), "stopping");
  }

  void publishPose(const PoseOutput& pose) {
    const SteadyTime start = Clock::now();
    sink.onPose(pose, start);
    const double latency = msBetween(pose.arrival, Clock::now());
    pose_latencies.emplace_back(pose.header.stamp_ns, latency);
    odometry_latency.add(latency);
  }

  void publishOne(ScanOutput& out) {
    // A scan's pose comes before its output in the same queue, and outputs come in scan order
    // (those without a pose never had an entry), so the match is at the front.
    if (!pose_latencies.empty() && pose_latencies.front().first == out.header.stamp_ns) {
      out.pose_sent = true;
      out.pose_latency_ms = pose_latencies.front().second;
      pose_latencies.pop_front();
    }
    const SteadyTime start = Clock::now();
    sink.onScan(out, start);
    const SteadyTime end = Clock::now();
    ++scans_published;
    ++period_scans;
    decode_latency.add(out.decode_ms);
    if (out.result) {
      estimate_latency.add(out.result->times.total);
      last_condition_rotation = out.result->condition_rotation;
      last_condition_position = out.result->condition_position;
      state = dds::trackingState(out.result->state);
      if (out.result->has_pose) {
        ++period_odometry;
        map_version = out.result->map_delta.version;
        map_points = out.result->mapping.map_points;
      }
      if (!out.result->message.empty()) last_message = out.result->message;
    } else {
      last_message = "scan stamped " + std::to_string(out.header.stamp_ns) +
                     " ns not decoded: " + out.decode_error;
    }

    publish_latency.add(msBetween(start, end));
    end_to_end_latency.add(msBetween(out.arrival, end));
  }

  void publishStatus(SteadyTime now, const char* forced_state = nullptr) {
    const double period = std::max(1e-3, msBetween(last_status, now) * 1e-3);
    dds::StatusMessage s;
    s.header.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
    s.state = forced_state ? forced_state : dds::toString(state);
    s.message = last_message;
    if (const uint64_t dropped = scans_dropped; dropped > 0)
      s.message += (s.message.empty() ? "" : "; ") + std::to_string(dropped) +
                   " scans dropped: the estimator is behind or the IMU missing";
    s.uptime_s = msBetween(started, now) * 1e-3;
    const uint64_t imu = imu_received, scans = scans_received;
    s.imu_rate_hz = static_cast<double>(imu - period_imu_mark) / period;
    s.points_rate_hz = static_cast<double>(scans - period_scan_mark) / period;
    s.odometry_rate_hz = static_cast<double>(period_odometry) / period;
    period_imu_mark = imu;
    period_scan_mark = scans;
    period_odometry = 0;
    period_scans = 0;
    s.imu_received = imu;
    s.scans_received = scans;
    s.scans_processed = scans_published;
    s.scans_dropped = scans_dropped;
    s.scans_rejected = scans_rejected;
    s.imu_rejected = imu_rejected;
    s.queue_overflows = imu_overflows;
    s.latency = {decode_latency.take(), estimate_latency.take(), publish_latency.take(),
                 end_to_end_latency.take(), odometry_latency.take()};
    s.queues = {{"imu", static_cast<uint32_t>(imu_queue.size_approx()),
                 static_cast<uint32_t>(config.imu_queue)},
                {"clouds", static_cast<uint32_t>(cloud_queue.size_approx()),
                 static_cast<uint32_t>(config.cloud_queue)},
                {"scans", static_cast<uint32_t>(scan_queue.size_approx()),
                 static_cast<uint32_t>(config.scan_queue)},
                {"outputs", static_cast<uint32_t>(output_queue.size_approx()),
                 static_cast<uint32_t>(config.output_queue)}};
    for (const auto& [kind, n] : issue_log.seen()) s.input_issues.push_back({kind, n});
    s.condition_rotation = last_condition_rotation;
    s.condition_position = last_condition_position;
    s.map_version = map_version;
    s.map_points = map_points;
    s.memory = {{"process_rss", residentBytes()},
                {"long_term_map", memory_long_term},
                {"temporal_window", memory_window},
                {"static_map", memory_static},
                {"heap_in_use", heapInUseBytes()}};
    last_status = now;
    sink.onStatus(s);
  }

  void pushRaw(RawCloud&& raw);  // the cloud callback's thread

  void stop() {
    if (stopped) return;
    stopped = true;
    accepting = false;
    decode_wake.signal();
    decode_thread.join();
    estimate_wake.signal();
    estimate_thread.join();
    publish_wake.signal();
    publish_thread.join();
  }

  PipelineConfig config;
  ScanSink& sink;
  ReaderWriterQueue<io::ImuMessage> imu_queue;
  ReaderWriterQueue<RawCloud> cloud_queue;
  ReaderWriterQueue<DecodedScan> scan_queue;
  ReaderWriterQueue<Output> output_queue;
  Semaphore decode_wake, estimate_wake, publish_wake;

  std::atomic<bool> accepting{true}, decode_done{false}, estimate_done{false};
  bool stopped = false;
  bool pose_seen = false;                      // estimator thread only
  int64_t last_stamp_before_pose = INT64_MIN;  // estimator thread only
  uint64_t map_copies_served = 0;              // estimator thread only
  std::atomic<double> status_period, max_lag;  // reloadable
  std::atomic<int64_t> heartbeat_ns[3];
  // Input side: written by the callbacks and the decoder, read by the status report.
  std::atomic<uint64_t> imu_received{0}, imu_rejected{0}, imu_overflows{0};
  std::atomic<uint64_t> scans_received{0}, scans_dropped{0}, scans_rejected{0};
  std::atomic<uint64_t> scans_published{0};
  // The estimator's maps, bytes, as last sampled (sampleMemory, estimator thread).
  std::atomic<uint64_t> memory_long_term{0}, memory_window{0}, memory_static{0};
  SteadyTime last_memory_sample = Clock::now();  // estimator thread only
  uint64_t next_index = 0;                       // cloud callback only
  // The cloud kinds are reported by the decoder thread, the IMU kinds by the IMU callback.
  run::InputIssueLog issue_log;
  run::ImuChecks imu_checks;                      // IMU callback only
  run::CloudChecks cloud_checks;                  // decoder thread only
  std::atomic<int64_t> newest_imu_ns{INT64_MIN};  // written by the IMU callback, read by the
                                                  // cloud callback

  // Publish thread only.
  SteadyTime started = Clock::now(), last_status = Clock::now();
  uint64_t period_imu_mark = 0, period_scan_mark = 0, period_odometry = 0, period_scans = 0;
  LatencyWindow decode_latency{"decode"}, estimate_latency{"estimate"}, publish_latency{"publish"},
      end_to_end_latency{"end_to_end"}, odometry_latency{"odometry"};
  std::deque<std::pair<int64_t, double>> pose_latencies;  // (stamp, ms) of poses sent, not yet
                                                          // followed by their ScanOutput
  dds::TrackingState state = dds::TrackingState::kInitialising;
  double last_condition_rotation = 0, last_condition_position = 0;
  uint64_t map_version = 0, map_points = 0;
  std::string last_message;

  std::thread decode_thread, estimate_thread, publish_thread;
};

Pipeline::Pipeline(const PipelineConfig& config, ScanSink& sink)
    : impl_(std::make_unique<Impl>(config, sink)) {}

Pipeline::~Pipeline() { stop(); }

void Pipeline::pushImu(io::ImuMessage&& imu) {
  Impl& p = *impl_;
  if (!p.accepting) return;
  ++p.imu_received;
  if (!p.imu_checks.admit(imu)) {
    ++p.imu_rejected;
    return;
  }
  p.newest_imu_ns = imu.header.stamp_ns;
  if (!p.imu_queue.try_enqueue(std::move(imu))) {
    ++p.imu_overflows;
    return;
  }
  p.estimate_wake.signal();
}

void Pipeline::Impl::pushRaw(RawCloud&& raw) {
  if (!accepting) return;
  ++scans_received;
  raw.arrival = Clock::now();
  raw.newest_imu_ns = newest_imu_ns;
  raw.index = next_index++;
  if (!cloud_queue.try_enqueue(std::move(raw))) {
    ++scans_dropped;  // the decoder itself is behind: same policy, drop newest
    return;
  }
  decode_wake.signal();
}

void Pipeline::pushCloud(io::PointCloud2Message&& cloud) {
  impl_->pushRaw(RawCloud{std::move(cloud), {}, 0, INT64_MIN});
}

void Pipeline::pushLivox(io::LivoxCustomMessage&& cloud) {
  impl_->pushRaw(RawCloud{std::move(cloud), {}, 0, INT64_MIN});
}

void Pipeline::stop() { impl_->stop(); }

void Pipeline::setStatusPeriod(double seconds) { impl_->status_period = seconds; }

void Pipeline::setMaxLag(double seconds) { impl_->max_lag = seconds; }

Pipeline::Counters Pipeline::counters() const {
  const Impl& p = *impl_;
  Counters c;
  c.imu_received = p.imu_received;
  c.imu_rejected = p.imu_rejected;
  c.imu_overflows = p.imu_overflows;
  c.scans_received = p.scans_received;
  c.scans_dropped = p.scans_dropped;
  c.scans_rejected = p.scans_rejected;
  c.scans_published = p.scans_published;
  c.process_rss_bytes = residentBytes();
  c.heap_in_use_bytes = heapInUseBytes();
  c.long_term_map_bytes = p.memory_long_term;
  c.temporal_window_bytes = p.memory_window;
  c.static_map_bytes = p.memory_static;
  return c;
}

double Pipeline::stalestStageSeconds() const {
  const int64_t now = nowNs();
  int64_t oldest = now;
  for (const auto& h : impl_->heartbeat_ns) oldest = std::min<int64_t>(oldest, h);
  return static_cast<double>(now - oldest) * 1e-9;
}

}  // namespace stlio::daemon
