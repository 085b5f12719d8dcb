// The daemon's pipeline without DDS: its threads give the serial estimator's results, one output
// per accepted scan in input order; when the estimator falls behind, whole scans are dropped and
// counted; bad IMU samples are refused. (Also built with -fsanitize=thread: tools/tsan.sh.)
#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <limits>
#include <thread>

#include "../run/run_test_data.hpp"
#include "stlio/daemon/pipeline.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/imu_convert.hpp"
#include "stlio/run/run_config.hpp"

using namespace stlio;

namespace {

struct Recording {
  std::vector<io::ImuMessage> imu;
  std::vector<io::PointCloud2Message> clouds;
  std::vector<bool> cloud_after_imu;  // bag order: entry i is true for a cloud, false for IMU
};

// Each case simulates into its own folder: ctest runs the cases as parallel processes.
Recording recording(const std::string& name) {
  Recording out;
  const std::string bag = run::test::simulate(
      std::string(STLIO_TEST_DATA_DIR) + "/daemon_pipeline_" + name, "vlp16", 5.0);
  io::BagHandlers h;
  h.imu = [&](const std::string&, int64_t, const io::ImuMessage& m) {
    out.imu.push_back(m);
    out.cloud_after_imu.push_back(false);
  };
  h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
    out.clouds.push_back(m);
    out.cloud_after_imu.push_back(true);
  };
  io::BagReader(bag).read({}, h);
  return out;
}

// Under TSan (tools/sanitize.sh) the estimator's own TBB loops run on the calling thread: TBB
// is not instrumented, so TSan would take its work-stealing for races (and crawl). What is
// checked is the pipeline's threads and queues, which do not use TBB.
#ifdef STLIO_TSAN
const tbb::global_control kOneTbbThread(tbb::global_control::max_allowed_parallelism, 1);
#endif

daemon::PipelineConfig pipelineConfig() {
  const run::RunConfig sensor = run::loadRunConfig(run::test::sensorConfig("vlp16"));
  daemon::PipelineConfig c;
  c.lio = sensor.lio;
  c.decode = sensor.input.decode;
  c.status_period = 0.05;
  return c;
}

class CollectingSink : public daemon::ScanSink {
 public:
  void onPose(const daemon::PoseOutput& pose, daemon::SteadyTime) override {
    poses.push_back(pose);
    events.emplace_back('p', pose.header.stamp_ns);
  }
  void onScan(const daemon::ScanOutput& output, daemon::SteadyTime) override {
    outputs.push_back(output);
    events.emplace_back('s', output.header.stamp_ns);
  }
  std::vector<daemon::PoseOutput> poses;
  std::vector<std::pair<char, int64_t>> events;  // 'p' pose, 's' scan output; with the stamp
  void onStatus(const dds::StatusMessage& status) override { statuses.push_back(status); }
  std::vector<daemon::ScanOutput> outputs;
  std::vector<dds::StatusMessage> statuses;
};

}  // namespace

TEST_CASE("the pipeline gives the serial estimator's results, every scan once, in input order") {
  const Recording rec = recording("order");
  daemon::PipelineConfig config = pipelineConfig();
  // Nothing dropped: this case is about order (the clouds may run far ahead of the IMU here).
  config.cloud_queue = config.scan_queue = 1024;
  config.max_lag = 1e9;
  config.limits.max_clock_offset = 1e9;  // nor refused for running ahead of the IMU
  // Serial reference: the estimator fed in bag order on this thread.
  std::vector<ScanResult> serial;
  {
    Lio lio(config.lio);
    size_t i_imu = 0, i_cloud = 0;
    for (bool is_cloud : rec.cloud_after_imu) {
      if (is_cloud) {
        lio.addScan(io::decodePointCloud2(rec.clouds[i_cloud++], config.decode));
      } else {
        lio.addImu(io::toImuSample(rec.imu[i_imu++], AccelUnit::kMetersPerSecondSquared));
      }
      while (lio.ready()) serial.push_back(lio.processNext());
    }
    for (ScanResult& r : lio.flush()) serial.push_back(std::move(r));
  }

  CollectingSink sink;
  const size_t broken = 20;  // this cloud loses half its data: not decodable
  daemon::Pipeline::Counters at_stop;
  {
    daemon::Pipeline pipeline(config, sink);
    // IMU from its own thread, as the two DDS callbacks would.
    std::thread imu_thread([&] {
      for (io::ImuMessage m : rec.imu) pipeline.pushImu(std::move(m));
    });
    for (size_t i = 0; i < rec.clouds.size(); ++i) {
      io::PointCloud2Message m = rec.clouds[i];
      if (i == broken) m.data.resize(m.data.size() / 2);
      pipeline.pushCloud(std::move(m));
    }
    imu_thread.join();
    pipeline.stop();
    const daemon::Pipeline::Counters c = pipeline.counters();
    at_stop = c;
    CHECK(c.scans_received == rec.clouds.size());
    CHECK(c.scans_dropped == 0);
    CHECK(c.scans_rejected == 1);
    CHECK(c.scans_published == rec.clouds.size());
    CHECK(c.imu_received == rec.imu.size());
    CHECK(c.imu_rejected == 0);
  }
  REQUIRE(sink.outputs.size() == rec.clouds.size());
  size_t i_serial = 0;
  for (size_t i = 0; i < sink.outputs.size(); ++i) {
    const daemon::ScanOutput& out = sink.outputs[i];
    CHECK(out.scan_index == i);
    CHECK(out.header.stamp_ns == rec.clouds[i].header.stamp_ns);
    CHECK(out.input_points == rec.clouds[i].width * rec.clouds[i].height);
    if (i == broken) {
      CHECK_FALSE(out.decoded);
      CHECK_FALSE(out.result.has_value());
      CHECK(out.decode_error.find("data") != std::string::npos);
      continue;
    }
    REQUIRE(out.result.has_value());
    // The serial run decoded the broken cloud whole: skip its result there.
    if (i_serial == broken) ++i_serial;
    const ScanResult& s = serial.at(i_serial++);
    if (i < broken) {  // after the gap the two estimators have seen different scans
      CHECK(out.result->world_T_body.matrix() == s.world_T_body.matrix());
      CHECK(out.result->labels == s.labels);
    }
    CHECK(out.result->header_stamp_ns == out.header.stamp_ns);
  }
  CHECK(sink.statuses.size() >= 2);
  CHECK(sink.statuses.back().state == "stopping");
  CHECK(sink.statuses.back().scans_processed == rec.clouds.size());
  // Memory: the process's, and the maps' as sampled when the estimator finished.
  CHECK(at_stop.process_rss_bytes > 0);
  CHECK(at_stop.heap_in_use_bytes > 0);
  CHECK(at_stop.long_term_map_bytes > 0);
  CHECK(at_stop.temporal_window_bytes > 0);
  CHECK(at_stop.static_map_bytes > 0);
  const std::vector<dds::MemoryUse>& memory = sink.statuses.back().memory;
  REQUIRE(memory.size() == 5);
  CHECK(memory[0].component == "process_rss");
  CHECK(memory[0].bytes > 0);
  CHECK(memory[1].component == "long_term_map");
  CHECK(memory[1].bytes == at_stop.long_term_map_bytes);
  CHECK(memory[2].component == "temporal_window");
  CHECK(memory[3].component == "static_map");
  CHECK(memory[3].bytes == at_stop.static_map_bytes);
  CHECK(memory[4].component == "heap_in_use");
  CHECK(memory[4].bytes > 0);

  // Every pose went to the sink once, early: right before its scan's output (nothing of another
  // scan in between), and equal to the pose in that output.
  size_t with_pose = 0, i_pose = 0;
  for (size_t e = 0; e < sink.events.size(); ++e) {
    if (sink.events[e].first != 'p') continue;
    REQUIRE(e + 1 < sink.events.size());
    CHECK(sink.events[e + 1] == std::make_pair('s', sink.events[e].second));
  }
  for (const daemon::ScanOutput& out : sink.outputs) {
    if (!out.result || !out.result->has_pose) {
      CHECK_FALSE(out.pose_sent);
      continue;
    }
    ++with_pose;
    CHECK(out.pose_sent);
    CHECK(out.pose_latency_ms >= 0);
    REQUIRE(i_pose < sink.poses.size());
    const daemon::PoseOutput& pose = sink.poses[i_pose++];
    CHECK(pose.header.stamp_ns == out.header.stamp_ns);
    CHECK(pose.partial.world_T_body.matrix() == out.result->world_T_body.matrix());
    CHECK(pose.partial.pose_cov == out.result->pose_cov);
    CHECK(pose.partial.velocity == out.result->velocity);
    CHECK(pose.partial.labels.empty());
  }
  CHECK(with_pose > 0);
  CHECK(sink.poses.size() == with_pose);
}

TEST_CASE("an estimator that falls behind drops whole scans, counted, and stays continuous") {
  const Recording rec = recording("drops");
  daemon::PipelineConfig config = pipelineConfig();
  config.cloud_queue = 1;
  config.scan_queue = 1;
  CollectingSink sink;
  daemon::Pipeline::Counters c;
  {
    daemon::Pipeline pipeline(config, sink);
    for (io::ImuMessage m : rec.imu) pipeline.pushImu(std::move(m));
    // Faster than any estimator: the clouds arrive back to back.
    for (io::PointCloud2Message m : rec.clouds) pipeline.pushCloud(std::move(m));
    pipeline.stop();
    c = pipeline.counters();
  }
  CHECK(c.imu_overflows == 0);  // IMU is never dropped
  CHECK(c.scans_dropped > 0);
  CHECK(c.scans_published + c.scans_dropped == rec.clouds.size());
  REQUIRE(sink.outputs.size() == c.scans_published);
  uint64_t gaps = 0;
  for (size_t i = 1; i < sink.outputs.size(); ++i) {
    REQUIRE(sink.outputs[i].scan_index > sink.outputs[i - 1].scan_index);
    gaps += sink.outputs[i].scan_index - sink.outputs[i - 1].scan_index - 1;
  }
  gaps += sink.outputs.front().scan_index;
  gaps += rec.clouds.size() - 1 - sink.outputs.back().scan_index;
  CHECK(gaps == c.scans_dropped);  // the labels' scan_index shows exactly the dropped ones
  int with_pose = 0;
  for (const daemon::ScanOutput& out : sink.outputs) {
    REQUIRE(out.result.has_value());
    if (!out.result->has_pose) continue;
    ++with_pose;
    CHECK(out.result->world_T_body.matrix().allFinite());
    CHECK(out.result->world_T_body.translation().norm() < 20);  // the walk is a few metres
  }
  CHECK(with_pose > 0);
  CHECK(sink.statuses.back().scans_dropped == c.scans_dropped);
}

TEST_CASE("IMU samples out of order, repeated or not finite are refused and counted") {
  const Recording rec = recording("imu");
  CollectingSink sink;
  daemon::Pipeline pipeline(pipelineConfig(), sink);
  io::ImuMessage a = rec.imu[0], b = rec.imu[1];
  pipeline.pushImu(io::ImuMessage(b));
  pipeline.pushImu(io::ImuMessage(a));  // older
  pipeline.pushImu(io::ImuMessage(b));  // repeated
  io::ImuMessage bad = rec.imu[2];
  bad.linear_acceleration.x() = std::numeric_limits<double>::quiet_NaN();
  pipeline.pushImu(std::move(bad));
  pipeline.pushImu(io::ImuMessage(rec.imu[3]));
  pipeline.stop();
  const daemon::Pipeline::Counters c = pipeline.counters();
  CHECK(c.imu_received == 5);
  CHECK(c.imu_rejected == 3);
}

TEST_CASE("without IMU, scans wait in the estimator up to the lag bound and the rest are dropped") {
  const Recording rec = recording("no_imu");
  daemon::PipelineConfig config = pipelineConfig();
  config.cloud_queue = config.scan_queue = 1024;
  config.max_lag = 0.45;  // + the 1 s initialisation window: scans up to 1.45 s after the first
  CollectingSink sink;
  daemon::Pipeline::Counters c;
  {
    daemon::Pipeline pipeline(config, sink);
    for (size_t i = 0; i < 30; ++i) pipeline.pushCloud(io::PointCloud2Message(rec.clouds[i]));
    pipeline.stop();
    c = pipeline.counters();
  }
  CHECK(c.scans_received == 30);
  CHECK(c.scans_dropped == 15);  // 10 Hz: scans 0-14 are within 1.45 s of scan 0
  REQUIRE(sink.outputs.size() == 15);
  for (const daemon::ScanOutput& out : sink.outputs) {
    REQUIRE(out.result.has_value());  // returned at the end, without a pose
    CHECK_FALSE(out.result->has_pose);
  }
  CHECK(sink.statuses.back().message.find("scans dropped") != std::string::npos);
}
