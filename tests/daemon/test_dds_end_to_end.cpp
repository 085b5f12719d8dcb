// stlio-replay -> stliod -> stlio-record over loopback DDS, against stlio-run on the same bag.
#include <sys/wait.h>

#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <csignal>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "../dds/dds_test_helpers.hpp"
#include "../dds/ros2_bag_writer.hpp"
#include "../eval/run_program.hpp"
#include "../run/run_test_data.hpp"
#include "background_process.hpp"
#include "daemon_test_setup.hpp"
#include "map_follower.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/label_cloud.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using stlio::eval::test::runProgram;
using stlio::test::BackgroundProcess;
using stlio::test::caseDir;
using stlio::test::waitUntil;

namespace {

std::vector<std::string> replayArgs(const std::string& bag, int domain) {
  return {STLIO_REPLAY_PROGRAM, bag, "--fast", "--domain", std::to_string(domain), "-q"};
}

std::vector<Eigen::Vector3f> pcdPoints(const std::string& path) {
  std::vector<Eigen::Vector3f> out;
  for (const io::PcdPoint& p : io::readPcd(path).points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace

// stlio-run on `bag` into DIR/run.
static void runOffline(const std::string& dir, const std::string& bag, const std::string& sensor) {
  const auto offline = runProgram(
      {STLIO_RUN_PROGRAM, bag, "--config", sensor, "--out", dir + "/run", "--quiet"}, dir);
  REQUIRE(offline.exit_code == 0);
}

// `replay_bag` through replay -> stliod -> record in DIR, every output compared with the
// offline run in OFFLINE/run: the same estimator on the same inputs gives identical bytes,
// whatever the DDS timing.
static void checkDaemonEqualsRun(const std::string& dir, const std::string& offline,
                                 const std::string& replay_bag, const std::string& sensor,
                                 int domain, const std::string& points_type,
                                 const std::vector<std::string>& recorder_extra = {}) {
  const std::string config = stlio::test::writeDaemonConfig(dir, sensor, domain, "",
                                                            "  points_type: " + points_type + "\n");
  BackgroundProcess daemon({STLIO_DAEMON_PROGRAM, "--config", config}, dir + "/stliod.log");
  std::vector<std::string> recorder_args = {
      STLIO_RECORD_PROGRAM,   "--out",         dir + "/rec", "--config", sensor, "--domain",
      std::to_string(domain), "--points-type", points_type};
  recorder_args.insert(recorder_args.end(), recorder_extra.begin(), recorder_extra.end());
  BackgroundProcess recorder(recorder_args, dir + "/record.log");
  const auto replay = runProgram(replayArgs(replay_bag, domain), dir);
  INFO(replay.err);
  CHECK(replay.exit_code == 0);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait() == 0);
  INFO(daemon.log());
  CHECK(recorder.wait() == 0);
  INFO(recorder.log());

  const std::string run_tum = run::test::slurp(offline + "/run/trajectory.tum");
  CHECK(run::test::lines(offline + "/run/trajectory.tum").size() > 40);
  CHECK(run::test::slurp(dir + "/rec/trajectory.tum") == run_tum);
  CHECK(run::test::slurp(dir + "/state/trajectory.tum") == run_tum);
  const auto run_labels = run::test::readLabelClouds(offline + "/run/outputs.bag");
  const auto rec_labels = run::test::readLabelClouds(dir + "/rec/outputs.bag");
  REQUIRE(rec_labels.size() == run_labels.size());
  for (size_t i = 0; i < run_labels.size(); ++i) {
    CHECK(rec_labels[i].header.stamp_ns == run_labels[i].header.stamp_ns);
    CHECK(rec_labels[i].data == run_labels[i].data);
  }
  CHECK(run::test::slurp(dir + "/rec/outputs.bag") ==
        run::test::slurp(offline + "/run/outputs.bag"));
  CHECK(pcdPoints(dir + "/rec/static_map.pcd") == pcdPoints(offline + "/run/static_map.pcd"));
  CHECK(pcdPoints(dir + "/state/static_map.pcd") == pcdPoints(offline + "/run/static_map.pcd"));
  CHECK(daemon.log().find("0 dropped, 0 rejected") != std::string::npos);
}

// A simulated 8 s VLP-16 bag, stliod on its own domain with `extra` config lines, and a count
// of the labels it publishes.
struct LiveDaemon {
  LiveDaemon(const std::string& name, int domain_id, const std::string& extra = "")
      : domain(domain_id),
        dir(caseDir(name)),
        bag(run::test::simulate(dir, "vlp16", 8.0)),
        sensor(run::test::sensorConfig("vlp16")),
        daemon({STLIO_DAEMON_PROGRAM, "--config",
                stlio::test::writeDaemonConfig(dir, sensor, domain, extra)},
               dir + "/stliod.log"),
        participant(static_cast<uint32_t>(domain)),
        labels(participant, "rt/stlio/labels", dds::reliableQos(),
               [this](dds::ScanLabelsMessage&&) { ++scans; }) {}
  int domain;
  std::string dir, bag, sensor;
  BackgroundProcess daemon;
  dds::Participant participant;
  std::atomic<int> scans{0};
  dds::Reader<dds::ScanLabelsMessage> labels;
};

TEST_CASE("replay -> stliod -> record gives stlio-run's trajectory, labels and map") {
  const std::string dir = caseDir("same_as_run");
  const std::string bag = run::test::simulate(dir, "vlp16", 8.0);
  runOffline(dir, bag, run::test::sensorConfig("vlp16"));
  checkDaemonEqualsRun(dir, dir, bag, run::test::sensorConfig("vlp16"), 61, "pointcloud2",
                       {"--mcap"});

  // outputs.mcap, read by an independent implementation (@mcap/core with CRC checks, CDR by
  // @foxglove/rosmsg2-serialization from the file's own schemas), holds the same scans.
  const auto summary =
      stlio::test::runRos2Tool("mcap_summary.js", {dir + "/rec/outputs.mcap"}, dir);
  INFO(summary.err);
  REQUIRE(summary.exit_code == 0);
  const nlohmann::json topics = nlohmann::json::parse(summary.out);
  const auto& odometry = topics.at("/stlio/odometry");
  const auto& labels = topics.at("/stlio/labels");
  CHECK(odometry.at("type") == "nav_msgs/msg/Odometry");
  CHECK(labels.at("type") == "sensor_msgs/msg/PointCloud2");
  const std::vector<io::StampedPose> poses = io::readTum(dir + "/run/trajectory.tum");
  REQUIRE(odometry.at("items").size() == poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto& item = odometry.at("items")[i];
    CHECK(item[2].get<double>() == poses[i].position.x());
    CHECK(item[3].get<double>() == poses[i].position.y());
    CHECK(item[4].get<double>() == poses[i].position.z());
  }
  const auto clouds = run::test::readLabelClouds(dir + "/run/outputs.bag");
  REQUIRE(labels.at("items").size() == clouds.size());
  for (size_t i = 0; i < clouds.size(); ++i) {
    std::array<int64_t, 4> histogram{};
    const uint32_t n = clouds[i].width * clouds[i].height;
    for (uint32_t p = 0; p < n; ++p)
      ++histogram.at(clouds[i].data[p * clouds[i].point_step + run::kLabelOffset]);
    const auto& item = labels.at("items")[i];
    CHECK(item[2].get<int64_t>() == n);
    for (int l = 0; l < 4; ++l) CHECK(item[3 + l].get<int64_t>() == histogram[l]);
  }
}

TEST_CASE(
    "Livox CustomMsg over DDS (livox_interfaces, as an Avia's ROS 2 driver) gives stlio-run's "
    "outputs") {
  const std::string dir = caseDir("same_as_run_livox");
  const std::string bag = run::test::simulate(dir, "avia", 6.0);  // livox_ros_driver/CustomMsg
  runOffline(dir, bag, run::test::sensorConfig("avia"));
  checkDaemonEqualsRun(dir, dir, bag, run::test::sensorConfig("avia"), 67, "livox_interfaces");
}

TEST_CASE("ROS 2 bags from an independent writer replay into stliod as their ROS 1 bag does") {
  const std::string dir = caseDir("ros2_bags");
  const std::string bag = run::test::simulate(dir, "vlp16", 5.0);
  const std::string sensor = run::test::sensorConfig("vlp16");
  runOffline(dir, bag, sensor);
  // The same recording as MCAP (zstd, lz4, uncompressed chunks) and sqlite3, written by
  // @mcap/core / better-sqlite3 with CDR from @foxglove/rosmsg2-serialization.
  stlio::test::writeRos2Bags(dir, bag);
  for (const char* kind : {"-zstd.mcap", "-lz4.mcap", "-none.mcap", ".db3"}) {
    const std::string file = dir + "/ros2" + kind;
    INFO(file);
    const std::string run_dir = dir + "/daemon" + kind;
    fs::create_directories(run_dir);
    checkDaemonEqualsRun(run_dir, dir, file, sensor, 69, "pointcloud2");
  }
}

// A subscriber that joins `live`'s daemon 40 scans into the replay, after the deltas it keeps
// (delta_history 8), and follows the map until the daemon stops. Returns the daemon's log.
static std::string joinLate(LiveDaemon& live, record::MapFollower& follower,
                            uint64_t& first_delta) {
  std::thread replay([&] { runProgram(replayArgs(live.bag, live.domain), live.dir); });
  REQUIRE(waitUntil([&] { return live.scans.load() >= 40; }, 30));
  dds::Reader<dds::MapDeltaMessage> deltas(live.participant, "rt/stlio/map_delta",
                                           dds::latchedQos(1000));
  dds::Reader<dds::MapSnapshotMessage> snapshots(live.participant, "rt/stlio/map_snapshot",
                                                 dds::latchedQos(1));
  auto drain = [&] {
    for (auto& d : deltas.take()) {
      if (first_delta == 0) first_delta = d.delta.version;
      follower.addDelta(d.delta);
    }
    for (auto& s : snapshots.take()) follower.addSnapshot(s.snapshot);
  };
  while (live.daemon.running() && live.scans.load() < 80) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  replay.join();
  live.daemon.signal(SIGTERM);
  REQUIRE(live.daemon.wait() == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drain();
  return live.daemon.log();
}

TEST_CASE("a late subscriber rebuilds the map from a snapshot and the deltas after it") {
  LiveDaemon live("late_joiner", 62, "snapshot_period: 0.5\ndelta_history: 8\n");
  record::MapFollower follower;
  uint64_t first_delta = 0;
  joinLate(live, follower, first_delta);
  CHECK(first_delta > 1);  // it did miss the start
  CHECK(follower.snapshotsUsed() >= 1);
  REQUIRE(follower.synchronised());
  CHECK(follower.snapshot().points == pcdPoints(live.dir + "/state/static_map.pcd"));
}

TEST_CASE("snapshots go to readers only: none while nobody listens, one at once for a joiner") {
  // Never due by the period in an 8 s bag: the one snapshot is the joiner's.
  LiveDaemon live("snapshot_on_join", 75, "snapshot_period: 1000\ndelta_history: 8\n");
  record::MapFollower follower;
  uint64_t first_delta = 0;
  const std::string log = joinLate(live, follower, first_delta);
  INFO(log);
  CHECK(first_delta > 1);
  REQUIRE(follower.synchronised());
  CHECK(follower.snapshotsUsed() == 1);
  CHECK(follower.snapshot().points == pcdPoints(live.dir + "/state/static_map.pcd"));
  // The stopped: line counts them: the first delta found no reader, the join made one.
  CHECK(log.find("; map snapshots 1\n") != std::string::npos);
}

TEST_CASE("the map copy is held only while a snapshot reader is about") {
  // At real time (8 s): a reader comes, leaves, and another comes while the daemon runs.
  LiveDaemon live("copy_on_demand", 76, "snapshot_period: 1.0\nstatus_period: 0.1\n");
  std::atomic<int64_t> copy_bytes{-1};  // as the latest status gives it
  dds::Reader<dds::StatusMessage> status(live.participant, "rt/stlio/status", dds::reliableQos(),
                                         [&](dds::StatusMessage&& s) {
                                           for (const dds::MemoryUse& m : s.memory)
                                             if (m.component == "static_map_copy")
                                               copy_bytes = static_cast<int64_t>(m.bytes);
                                         });
  std::vector<std::string> args = replayArgs(live.bag, live.domain);
  args[2] = "--rate=1";  // instead of --fast
  BackgroundProcess replay(args, live.dir + "/replay.log");
  REQUIRE(waitUntil([&] { return live.scans.load() >= 15; }, 30));
  CHECK(copy_bytes.load() == 0);  // nobody asked for the map
  // The trajectory goes to the state folder as it comes, not at the end.
  CHECK(run::test::lines(live.dir + "/state/trajectory.tum.part").size() >= 5);
  const auto snapshotOf = [&](dds::Reader<dds::MapSnapshotMessage>& reader) {
    std::vector<dds::MapSnapshotMessage> got;
    waitUntil(
        [&] {
          for (auto& s : reader.take()) got.push_back(std::move(s));
          return !got.empty();
        },
        5);
    return got;
  };
  {
    dds::Reader<dds::MapSnapshotMessage> first(live.participant, "rt/stlio/map_snapshot",
                                               dds::latchedQos(1));
    const auto got = snapshotOf(first);
    REQUIRE(!got.empty());
    CHECK(got.back().snapshot.points.size() > 1000);
    CHECK(waitUntil([&] { return copy_bytes.load() > 0; }, 2));
  }
  // Gone 1 s of scan time after its reader: its memory back.
  CHECK(waitUntil([&] { return copy_bytes.load() == 0; }, 4));
  const int scans_at_second_join = live.scans.load();
  CHECK(scans_at_second_join < 70);  // the replay is still on: the test saw what it meant to
  // The next reader gets a copy made anew, and with the deltas after it, the daemon's final map.
  dds::Reader<dds::MapDeltaMessage> deltas(live.participant, "rt/stlio/map_delta",
                                           dds::latchedQos(1000));
  dds::Reader<dds::MapSnapshotMessage> second(live.participant, "rt/stlio/map_snapshot",
                                              dds::latchedQos(1));
  record::MapFollower follower;
  const auto got = snapshotOf(second);
  REQUIRE(!got.empty());
  for (const auto& s : got) follower.addSnapshot(s.snapshot);
  CHECK(waitUntil([&] { return copy_bytes.load() > 0; }, 2));
  CHECK(replay.wait() == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  live.daemon.signal(SIGTERM);
  REQUIRE(live.daemon.wait() == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (auto& d : deltas.take()) follower.addDelta(d.delta);
  for (auto& s : second.take()) follower.addSnapshot(s.snapshot);
  const std::string log = live.daemon.log();
  INFO(log);
  REQUIRE(follower.synchronised());
  CHECK(follower.snapshot().points == pcdPoints(live.dir + "/state/static_map.pcd"));
}

TEST_CASE("killing the replay mid-run and restarting it ends cleanly") {
  LiveDaemon live("replay_restart", 63);
  const std::string &dir = live.dir, &bag = live.bag;
  const int domain = live.domain;
  BackgroundProcess& daemon = live.daemon;
  std::atomic<int>& scans = live.scans;
  {
    BackgroundProcess first(replayArgs(bag, domain), dir + "/replay1.log");
    REQUIRE(waitUntil([&] { return scans.load() >= 30; }, 30));
    first.signal(SIGKILL);
    CHECK(first.wait() == 128 + SIGKILL);
  }
  // From the start again: the daemon refuses the scans that go back in time and carries on.
  const auto second = runProgram(replayArgs(bag, domain), dir);
  CHECK(daemon.running());
  daemon.signal(SIGTERM);
  CHECK(daemon.wait() == 0);
  const std::string log = daemon.log();
  INFO(log);
  CHECK(log.find("stopped: scans") != std::string::npos);
  CHECK(log.find(" 0 rejected") == std::string::npos);  // the replayed scans were refused
  const std::vector<io::StampedPose> poses = io::readTum(dir + "/state/trajectory.tum");
  REQUIRE(poses.size() > 60);  // the whole bag: first run's part plus the second run's rest
  for (size_t i = 1; i < poses.size(); ++i) {
    CHECK(poses[i].time > poses[i - 1].time);
    CHECK(poses[i].position.allFinite());
  }
  CHECK(fs::file_size(dir + "/state/static_map.pcd") > 1000);
}

TEST_CASE("a recorder started mid-run writes the rest, with the daemon's whole map") {
  LiveDaemon live("late_recorder", 70);
  const std::string &dir = live.dir, &bag = live.bag, &sensor = live.sensor;
  const int domain = live.domain;
  BackgroundProcess& daemon = live.daemon;
  std::atomic<int>& scans = live.scans;
  BackgroundProcess replay(replayArgs(bag, domain), dir + "/replay.log");
  REQUIRE(waitUntil([&] { return scans.load() >= 30; }, 30));
  BackgroundProcess recorder({STLIO_RECORD_PROGRAM, "--out", dir + "/rec", "--config", sensor,
                              "--domain", std::to_string(domain)},
                             dir + "/record.log");
  CHECK(replay.wait() == 0);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait() == 0);
  CHECK(recorder.wait() == 0);
  INFO(recorder.log());
  // The map: whole (snapshot + deltas) and equal to the daemon's; the deltas check of the
  // folder started from the snapshot, so it holds too.
  CHECK(pcdPoints(dir + "/rec/static_map.pcd") == pcdPoints(dir + "/state/static_map.pcd"));
  const std::string summary = run::test::slurp(dir + "/rec/summary.json");
  CHECK(summary.find("\"replica_identical\": true") != std::string::npos);
  // The trajectory: the scans after the join, each pose as the daemon's own.
  const std::vector<std::string> all = run::test::lines(dir + "/state/trajectory.tum");
  const std::vector<std::string> recorded = run::test::lines(dir + "/rec/trajectory.tum");
  CHECK(recorded.size() > 20);
  CHECK(recorded.size() < all.size());
  const std::set<std::string> daemon_poses(all.begin(), all.end());
  for (const std::string& line : recorded) CHECK(daemon_poses.count(line) == 1);
}
