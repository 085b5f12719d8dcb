// stliod's input checks (issue 8): each kind of bad input is refused or reported as documented,
// counted on the status topic and logged (rate-limited); the daemon keeps going, reports the
// degraded state an IMU gap causes, recovers and never gives a non-finite pose.
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <mutex>

#include "../run/run_test_data.hpp"
#include "stlio/daemon/pipeline.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/run/input_checks.hpp"
#include "stlio/run/run_config.hpp"

using namespace stlio;
using run::InputIssue;
using run::StampOrder;

namespace {

struct Event {
  bool is_cloud = false;
  io::ImuMessage imu;
  io::PointCloud2Message cloud;
};

std::vector<Event> recording(const std::string& name) {
  std::vector<Event> out;
  const std::string bag =
      run::test::simulate(std::string(STLIO_TEST_DATA_DIR) + "/daemon_input_" + name, "vlp16", 5.0);
  io::BagHandlers h;
  h.imu = [&](const std::string&, int64_t, const io::ImuMessage& m) {
    Event e;
    e.imu = m;
    out.push_back(std::move(e));
  };
  h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
    Event e;
    e.is_cloud = true;
    e.cloud = m;
    out.push_back(std::move(e));
  };
  io::BagReader(bag).read({}, h);
  return out;
}

class Sink : public daemon::ScanSink {
 public:
  void onScan(const daemon::ScanOutput& output, daemon::SteadyTime) override {
    outputs.push_back(output);
  }
  void onStatus(const dds::StatusMessage& status) override { statuses.push_back(status); }
  std::vector<daemon::ScanOutput> outputs;
  std::vector<dds::StatusMessage> statuses;
};

struct Log {  // called from the IMU pusher's and the decoder's threads
  void add(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    lines.push_back(line);
  }
  size_t count(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex);
    size_t n = 0;
    for (const std::string& l : lines) n += l.find(what) != std::string::npos;
    return n;
  }
  std::mutex mutex;
  std::vector<std::string> lines;
};

daemon::PipelineConfig pipelineConfig(Log& log) {
  const run::RunConfig sensor = run::loadRunConfig(run::test::sensorConfig("vlp16"));
  daemon::PipelineConfig c;
  c.lio = sensor.lio;
  c.decode = sensor.input.decode;
  c.limits = sensor.input.limits;
  c.status_period = 0.05;
  // Pushed as fast as possible from one thread, in bag order: nothing may be dropped for lag.
  c.cloud_queue = c.scan_queue = 1024;
  c.max_lag = 1e9;
  c.log = [&log](const std::string& line) { log.add(line); };
  return c;
}

uint64_t issueCount(const dds::StatusMessage& s, const std::string& issue) {
  for (const dds::InputIssueCount& i : s.input_issues)
    if (i.issue == issue) return i.count;
  return 0;
}

void push(daemon::Pipeline& p, const Event& e) {
  if (e.is_cloud)
    p.pushCloud(io::PointCloud2Message(e.cloud));
  else
    p.pushImu(io::ImuMessage(e.imu));
}

void requireFinitePoses(const std::vector<daemon::ScanOutput>& outputs) {
  for (const daemon::ScanOutput& o : outputs) {
    if (!o.result || !o.result->has_pose) continue;
    REQUIRE(o.result->world_T_body.matrix().allFinite());
    REQUIRE(o.result->pose_cov.allFinite());
  }
}

}  // namespace

TEST_CASE("stamp order: repeats and steps back are refused, a jump waits for confirmation") {
  StampOrder order(5'000'000'000);  // 5 s
  CHECK(order.check(100) == StampOrder::Verdict::kOk);
  order.accept(100);
  CHECK(order.check(100) == StampOrder::Verdict::kRepeated);
  CHECK(order.check(99) == StampOrder::Verdict::kBackwards);
  CHECK(order.check(100 + 5'000'000'000) == StampOrder::Verdict::kOk);
  // One corrupt stamp 1000 s ahead: held, and the stream carries on from where it was.
  const int64_t far = 100 + 1'000'000'000'000;
  REQUIRE(order.check(far) == StampOrder::Verdict::kJump);
  order.holdJump(far);
  CHECK(order.check(200) == StampOrder::Verdict::kOk);
  order.accept(200);
  // A real outage: two stamps in order after the jump; the second one is taken.
  REQUIRE(order.check(far) == StampOrder::Verdict::kJump);
  order.holdJump(far);
  CHECK(order.check(far + 10'000'000) == StampOrder::Verdict::kOk);
  order.accept(far + 10'000'000);
  CHECK(order.check(far + 20'000'000) == StampOrder::Verdict::kOk);
}

TEST_CASE("IMU values against the full scale: saturated is reported, beyond twice it refused") {
  run::InputLimits limits;  // 16 g, 2000 deg/s
  ImuSample s;
  s.linear_acceleration = {0, 0, 9.81};
  CHECK_FALSE(run::checkImuValues(s, limits).has_value());
  s.linear_acceleration.x() = -16 * 9.80665;
  CHECK(run::checkImuValues(s, limits) == InputIssue::kImuSaturated);
  s.linear_acceleration.x() = 1e300;
  CHECK(run::checkImuValues(s, limits) == InputIssue::kImuImplausible);
  s.linear_acceleration.x() = 0;
  s.angular_velocity.z() = limits.imu_gyro_range;
  CHECK(run::checkImuValues(s, limits) == InputIssue::kImuSaturated);
  CHECK(run::refuses(InputIssue::kImuImplausible));
  CHECK_FALSE(run::refuses(InputIssue::kImuSaturated));
}

TEST_CASE("bad clouds are refused or reported by kind, counted on status and logged") {
  const std::vector<Event> rec = recording("clouds");
  Log log;
  Sink sink;
  daemon::PipelineConfig config = pipelineConfig(log);
  std::vector<size_t> cloud_events;
  for (size_t i = 0; i < rec.size(); ++i)
    if (rec[i].is_cloud) cloud_events.push_back(i);
  REQUIRE(cloud_events.size() == 50);
  const auto cloud = [&](size_t k) { return rec[cloud_events[k]].cloud; };
  const int64_t second = 1'000'000'000;
  uint64_t pushed = 0;
  {
    daemon::Pipeline pipeline(config, sink);
    size_t k = 0;  // clouds pushed so far
    for (size_t i = 0; i < rec.size(); ++i) {
      if (!rec[i].is_cloud) {
        push(pipeline, rec[i]);
        continue;
      }
      io::PointCloud2Message m = rec[i].cloud;
      switch (k) {
        case 10: {  // the previous cloud again
          pipeline.pushCloud(cloud(9));
          ++pushed;
          break;
        }
        case 15: {  // a corrupt stamp 1000 s ahead, then the stream goes on
          io::PointCloud2Message glitch = m;
          glitch.header.stamp_ns += 1000 * second;
          pipeline.pushCloud(std::move(glitch));
          ++pushed;
          break;
        }
        case 20: {  // no finite point
          for (size_t b = 0; b + 4 <= m.data.size(); b += 4) {
            const float nan = std::numeric_limits<float>::quiet_NaN();
            std::memcpy(&m.data[b], &nan, 4);
          }
          break;
        }
        case 25: {  // 2 million points, right after cloud 24
          io::PointCloud2Message big = cloud(24);
          big.header.stamp_ns += 1'000'000;
          big.width = 2'000'000;
          big.height = 1;
          big.row_step = big.width * big.point_step;
          big.data.assign(size_t{big.row_step}, 0);
          pipeline.pushCloud(std::move(big));
          ++pushed;
          break;
        }
        case 30:  // sizes disagree
          m.data.resize(m.data.size() / 2);
          break;
        case 35: {  // stamped 2 s after the newest IMU sample
          io::PointCloud2Message ahead = m;
          ahead.header.stamp_ns += 2 * second;
          pipeline.pushCloud(std::move(ahead));
          ++pushed;
          break;
        }
        default:
          break;
      }
      pipeline.pushCloud(std::move(m));
      ++pushed;
      ++k;
    }
    pipeline.stop();
    const daemon::Pipeline::Counters c = pipeline.counters();
    CHECK(c.scans_received == pushed);
    CHECK(c.scans_dropped == 0);
    CHECK(c.scans_rejected == 5);  // repeat, jump, too large, sizes, ahead of the IMU
  }
  REQUIRE(sink.outputs.size() == pushed);
  requireFinitePoses(sink.outputs);
  const dds::StatusMessage& status = sink.statuses.back();
  CHECK(issueCount(status, "cloud_stamp_repeated") == 1);
  CHECK(issueCount(status, "cloud_stamp_jump") == 1);
  CHECK(issueCount(status, "cloud_too_large") == 1);
  CHECK(issueCount(status, "cloud_malformed") == 1);
  CHECK(issueCount(status, "cloud_ahead_of_imu") == 1);
  CHECK(issueCount(status, "cloud_empty") == 1);
  CHECK(issueCount(status, "cloud_stamp_backwards") == 0);
  CHECK(status.scans_rejected == 5);
  for (const char* kind : {"cloud_stamp_repeated", "cloud_stamp_jump", "cloud_too_large",
                           "cloud_malformed", "cloud_ahead_of_imu", "cloud_empty"})
    CHECK(log.count(kind) == 1);
  CHECK(log.count("more than input.max_cloud_points") == 1);
  // A refused cloud still has its output, all FILTERED, with the reason.
  int refused = 0;
  for (const daemon::ScanOutput& o : sink.outputs) {
    if (o.decoded) continue;
    ++refused;
    CHECK_FALSE(o.decode_error.empty());
  }
  CHECK(refused == 5);
  // The stream went on after the corrupt stamp: the last output has a tracking pose.
  REQUIRE(sink.outputs.back().result.has_value());
  CHECK(sink.outputs.back().result->has_pose);
  CHECK(sink.outputs.back().result->state == LioState::kTracking);
}

TEST_CASE("an IMU gap of 1 s, a clipped and an absurd sample: counted, degraded, recovered") {
  const std::vector<Event> rec = recording("imu");
  Log log;
  Sink sink;
  daemon::PipelineConfig config = pipelineConfig(log);
  const int64_t t0 =
      rec.front().is_cloud ? rec.front().cloud.header.stamp_ns : rec.front().imu.header.stamp_ns;
  const int64_t second = 1'000'000'000;
  bool clipped = false, absurd = false;
  {
    daemon::Pipeline pipeline(config, sink);
    for (const Event& e : rec) {
      if (e.is_cloud) {
        push(pipeline, e);
        continue;
      }
      const int64_t t = e.imu.header.stamp_ns - t0;
      if (t > 3 * second && t < 4 * second) continue;  // the gap
      io::ImuMessage m = e.imu;
      if (!clipped && t > 2'500'000'000) {
        m.angular_velocity.z() = config.limits.imu_gyro_range;  // one axis at full scale
        clipped = true;
      } else if (!absurd && t > 4'500'000'000) {
        io::ImuMessage bad = m;
        bad.linear_acceleration.x() = 1e300;
        bad.header.stamp_ns -= 1;
        pipeline.pushImu(std::move(bad));
        absurd = true;
      }
      pipeline.pushImu(std::move(m));
    }
    pipeline.stop();
    const daemon::Pipeline::Counters c = pipeline.counters();
    CHECK(c.imu_rejected == 1);  // the absurd one
    CHECK(c.scans_dropped == 0);
    CHECK(c.scans_rejected == 0);
  }
  REQUIRE(clipped);
  REQUIRE(absurd);
  const dds::StatusMessage& status = sink.statuses.back();
  CHECK(issueCount(status, "imu_gap") == 1);
  CHECK(issueCount(status, "imu_saturated") == 1);
  CHECK(issueCount(status, "imu_implausible") == 1);
  CHECK(log.count("imu_gap: no IMU sample for") == 1);
  CHECK(log.count("imu_implausible") == 1);
  REQUIRE(sink.outputs.size() == 50);
  requireFinitePoses(sink.outputs);
  int degraded = 0;
  for (const daemon::ScanOutput& o : sink.outputs) {
    REQUIRE(o.result.has_value());
    if (o.result->state != LioState::kDegraded) continue;
    ++degraded;
    CHECK(o.result->message.find("IMU gap of") != std::string::npos);
  }
  CHECK(degraded >= 5);  // the scans inside the gap
  for (size_t i = sink.outputs.size() - 5; i < sink.outputs.size(); ++i)
    CHECK(sink.outputs[i].result->state == LioState::kTracking);
}
