// The estimator under the faults a robot meets (issue 8): an IMU gap of 1 s, missing scans, the
// LiDAR stopping while the platform moves, scans with no static structure, an IMU sample of
// absurd magnitude. Each must be reported (DEGRADED / LOST with a reason), recovered from with the
// map kept, and never give a non-finite pose. A clean run must report none of it.
#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <variant>

#include "stlio/core/lio.hpp"
#include "stlio/eval/trajectory_metrics.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/imu_convert.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/sim/scenario.hpp"
#include "stlio/sim/simulator.hpp"

namespace fs = std::filesystem;
using namespace stlio;

namespace {

using Event = std::variant<ImuSample, Scan>;

struct Recording {
  std::vector<Event> events;  // bag order
  eval::Trajectory gt;
};

// 10 s of the built-in street walk (stationary for the first 2 s), simulated once per process
// into the folder of the first case that asks: ctest runs each case as its own process, in
// parallel, so every case names its own folder.
const Recording& recording(const std::string& folder = "") {
  static const Recording rec = [&] {
    REQUIRE(!folder.empty());
    sim::Scenario sc = sim::parseScenario(sim::builtinScenarioYaml(), "builtin");
    sc.duration = 10;
    const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / ("lio_faults_" + folder);
    sim::SimOptions options;
    options.out_dir = dir.string();
    options.benchmark_frames = false;
    sim::runSimulation(sc, options);
    Recording r;
    io::BagHandlers h;
    h.imu = [&](const std::string&, int64_t, const io::ImuMessage& m) {
      r.events.emplace_back(io::toImuSample(m, AccelUnit::kMetersPerSecondSquared));
    };
    h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
      r.events.emplace_back(io::decodePointCloud2(m, {}));
    };
    io::BagReader((dir / "data.bag").string()).read({}, h);
    for (const auto& g : io::readTum((dir / "gt.tum").string()))
      r.gt.push_back({g.time, g.position, g.orientation});
    return r;
  }();
  return rec;
}

LioConfig config() {
  LioConfig c;
  c.body_T_lidar = sim::parseScenario(sim::builtinScenarioYaml(), "builtin").sensor.body_T_lidar;
  c.gyro_noise = 2e-3;
  c.accel_noise = 2e-2;
  return c;
}

// Edits one event: returns false to drop it.
using Fault = std::function<bool(Event&)>;

struct Run {
  std::vector<ScanResult> results;
  size_t map_voxels_before_end = 0;  // M_v size in the middle of the run
};

Run run(const Fault& fault) {
  Lio lio(config());
  Run out;
  const auto drain = [&] {
    while (lio.ready()) out.results.push_back(lio.processNext());
  };
  for (Event e : recording().events) {
    if (!fault(e)) continue;
    if (auto* imu = std::get_if<ImuSample>(&e))
      lio.addImu(*imu);
    else
      lio.addScan(std::move(std::get<Scan>(e)));
    drain();
  }
  for (auto& r : lio.flush()) out.results.push_back(std::move(r));
  return out;
}

double scanEnd(const Event& e) { return std::get<Scan>(e).end_time; }
bool isScan(const Event& e) { return std::holds_alternative<Scan>(e); }
double eventTime(const Event& e) {
  return isScan(e) ? std::get<Scan>(e).start_time : std::get<ImuSample>(e).time;
}
double firstTime() { return eventTime(recording().events.front()); }

// Largest position error (ATE alignment of the whole run) over the poses at or after `from` s
// into the recording.
double maxErrorAfter(const std::vector<ScanResult>& results, double from) {
  eval::Trajectory est;
  for (const ScanResult& r : results) {
    if (!r.has_pose) continue;
    eval::Pose p;
    p.time = r.time;
    p.position = r.world_T_body.translation();
    p.orientation = Eigen::Quaterniond(r.world_T_body.linear());
    est.push_back(p);
  }
  const eval::TrajectoryMetrics m = eval::evaluateTrajectory(recording().gt, est, {});
  double worst = 0;
  for (size_t i = 0; i < m.times.size(); ++i)
    if (m.times[i] >= firstTime() + from) worst = std::max(worst, m.errors[i]);
  return worst;
}

void requireFinitePoses(const std::vector<ScanResult>& results) {
  for (const ScanResult& r : results) {
    if (!r.has_pose) continue;
    REQUIRE(r.world_T_body.matrix().allFinite());
    REQUIRE(r.velocity.allFinite());
    REQUIRE(r.pose_cov.allFinite());
  }
}

int countState(const std::vector<ScanResult>& results, LioState s) {
  int n = 0;
  for (const ScanResult& r : results) n += r.state == s;
  return n;
}

bool anyMessage(const std::vector<ScanResult>& results, const std::string& what) {
  for (const ScanResult& r : results)
    if (r.message.find(what) != std::string::npos) return true;
  return false;
}

// The last ten scans of the run are TRACKING.
void requireRecovered(const std::vector<ScanResult>& results) {
  REQUIRE(!results.empty());
  for (size_t i = results.size() - 10; i < results.size(); ++i)
    CHECK(results[i].state == LioState::kTracking);
}

}  // namespace

TEST_CASE("a clean run reports no fault and stays on the ground truth") {
  recording("clean");
  const Run clean = run([](Event&) { return true; });
  REQUIRE(clean.results.size() == 100);
  requireFinitePoses(clean.results);
  CHECK(countState(clean.results, LioState::kDegraded) == 0);
  CHECK(countState(clean.results, LioState::kLost) == 0);
  CHECK(maxErrorAfter(clean.results, 0) < 0.1);
}

TEST_CASE("an IMU gap of 1 s while walking degrades the pose, then tracking resumes") {
  recording("imu_gap");
  const double gap_start = firstTime() + 5.0;
  const Run r = run([&](Event& e) {
    if (isScan(e)) return true;
    const double t = std::get<ImuSample>(e).time;
    return !(t > gap_start && t < gap_start + 1.0);
  });
  REQUIRE(r.results.size() == 100);  // the scans in the gap wait for the IMU, none is lost
  requireFinitePoses(r.results);
  CHECK(anyMessage(r.results, "IMU gap of"));
  CHECK(countState(r.results, LioState::kDegraded) >= 1);
  requireRecovered(r.results);
  INFO("max error after the gap " << maxErrorAfter(r.results, 6.0));
  CHECK(maxErrorAfter(r.results, 6.0) < 0.3);
}

TEST_CASE("5 missing scans degrade the next pose, then tracking resumes") {
  recording("missing");
  int scan = 0;
  const Run r = run([&](Event& e) {
    if (!isScan(e)) return true;
    const int i = scan++;
    return i < 50 || i >= 55;
  });
  REQUIRE(r.results.size() == 95);
  requireFinitePoses(r.results);
  CHECK(anyMessage(r.results, "scans missing"));
  CHECK(r.results[50].state == LioState::kDegraded);
  CHECK(r.results[49].state == LioState::kTracking);
  requireRecovered(r.results);
  CHECK(maxErrorAfter(r.results, 0) < 0.15);
}

TEST_CASE("the LiDAR stopping for 2 s while the platform walks on: degraded, then tracking") {
  recording("lidar_stop");
  const double stop = firstTime() + 4.0;
  const Run r = run([&](Event& e) {
    return !isScan(e) || scanEnd(e) < stop || std::get<Scan>(e).start_time > stop + 2.0;
  });
  REQUIRE(r.results.size() < 85);
  requireFinitePoses(r.results);
  CHECK(anyMessage(r.results, "scans missing"));
  requireRecovered(r.results);
  INFO("max error after the stop " << maxErrorAfter(r.results, 6.0));
  CHECK(maxErrorAfter(r.results, 6.0) < 0.3);
}

TEST_CASE("scans without static structure: degraded, lost after lost_after, then tracking") {
  recording("no_structure");
  // From 5 s to 7 s every scan keeps only its first 10 points: nothing to register against.
  const double from = firstTime() + 5.0, to = firstTime() + 7.0;
  const Run r = run([&](Event& e) {
    if (auto* s = std::get_if<Scan>(&e); s && s->start_time > from && s->end_time < to)
      s->points.resize(10);
    return true;
  });
  REQUIRE(r.results.size() == 100);
  requireFinitePoses(r.results);
  CHECK(countState(r.results, LioState::kDegraded) >= 5);
  CHECK(countState(r.results, LioState::kLost) >= 5);
  CHECK(anyMessage(r.results, "lost until a scan registers"));
  // Lost is declared only after lost_after s of IMU-only poses.
  for (const ScanResult& s : r.results)
    if (s.state == LioState::kLost) CHECK(s.time > from + config().health.lost_after - 0.1);
  requireRecovered(r.results);
  INFO("max error after the structure returns " << maxErrorAfter(r.results, 7.0));
  CHECK(maxErrorAfter(r.results, 7.0) < 0.3);
}

TEST_CASE("an IMU sample of absurd magnitude resets the filter, never a non-finite pose") {
  recording("absurd");
  const double at = firstTime() + 5.0;
  bool done = false;
  const Run r = run([&](Event& e) {
    if (auto* imu = std::get_if<ImuSample>(&e); imu && !done && imu->time > at) {
      imu->linear_acceleration = Eigen::Vector3d(1e300, -1e300, 1e300);  // finite, but overflows
      done = true;
    }
    return true;
  });
  REQUIRE(done);
  REQUIRE(r.results.size() == 100);
  requireFinitePoses(r.results);
  for (const ScanResult& s : r.results) CHECK(s.has_pose);
  CHECK(anyMessage(r.results, "reset to the last good pose"));
  requireRecovered(r.results);
  INFO("max error after the reset " << maxErrorAfter(r.results, 6.0));
  CHECK(maxErrorAfter(r.results, 6.0) < 0.3);
}
