// DDS Security over loopback (docs/security.md): the test PKI of tools/security/make_test_pki.sh,
// stliod, stlio-replay and stlio-record each with its own identity and permissions, everything
// encrypted. A participant without credentials, or with a certificate of another CA, is refused:
// it neither feeds the daemon nor reads its outputs. Every process gets its own CYCLONEDDS_URI;
// all of them (the secure ones too) are the loopback config: no traffic leaves lo.
#include <algorithm>
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "../dds/dds_test_helpers.hpp"
#include "../eval/run_program.hpp"
#include "../run/run_test_data.hpp"
#include "background_process.hpp"
#include "daemon_test_setup.hpp"
#include "stlio/io/tum.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using stlio::eval::test::runProgram;
using stlio::test::BackgroundProcess;
using stlio::test::caseDir;
using stlio::test::waitUntil;

namespace {

const std::string kPlainConfig = std::string(STLIO_SOURCE_DIR) + "/config/cyclonedds-loopback.xml";

// tools/security/make_test_pki.sh into DIR/NAME; a fresh CA pair on every call.
std::string makePki(const std::string& dir, const std::string& name) {
  const std::string pki = dir + "/" + name;
  const auto r = runProgram(
      {"/bin/bash", std::string(STLIO_SOURCE_DIR) + "/tools/security/make_test_pki.sh", pki}, dir);
  INFO("make_test_pki.sh: " << r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* who : {"stliod", "replay", "client"}) {
    // Loopback only, as config/cyclonedds-loopback.xml, and secured.
    const std::string xml = run::test::slurp(pki + "/" + who + "/cyclonedds.xml");
    INFO(pki << "/" << who << "/cyclonedds.xml:\n" << xml);
    CHECK(xml.find("<NetworkInterface name=\"lo\"/>") != std::string::npos);
    CHECK(xml.find("<AllowMulticast>false</AllowMulticast>") != std::string::npos);
    CHECK(xml.find("<Peer Address=\"127.0.0.1\"/>") != std::string::npos);
    REQUIRE(xml.find("<Security>") != std::string::npos);
  }
  return pki;
}

// The environment of a participant using the Cyclone config XML.
std::vector<std::string> ddsConfig(const std::string& xml) {
  return {"CYCLONEDDS_URI=file://" + xml};
}
std::string secureConfig(const std::string& pki, const std::string& who) {
  return pki + "/" + who + "/cyclonedds.xml";
}

// stliod's "stopped: scans N received, P published, D dropped, R rejected; IMU N (R rejected)".
struct DaemonCounts {
  bool found = false;
  long scans = 0, published = 0, imu = 0;
};
DaemonCounts stoppedCounts(const std::string& log) {
  static const std::regex line(
      R"(stopped: scans (\d+) received, (\d+) published, \d+ dropped, \d+ rejected; IMU (\d+))");
  std::smatch m;
  if (!std::regex_search(log, m, line)) return {};
  return {true, std::stol(m[1]), std::stol(m[2]), std::stol(m[3])};
}

// stlio-replay's "published N clouds".
long cloudsPublished(const std::string& log) {
  static const std::regex line(R"(stlio-replay: published (\d+) clouds)");
  std::smatch m;
  return std::regex_search(log, m, line) ? std::stol(m[1]) : -1;
}

// The poses in a recorder folder's trajectory.tum; none when there is no file.
std::vector<io::StampedPose> recordedPoses(const std::string& rec) {
  const std::string path = rec + "/trajectory.tum";
  return fs::exists(path) ? io::readTum(path) : std::vector<io::StampedPose>{};
}

// A replay that is flow-controlled by the daemon's acknowledgements (it needs them: only a
// permitted one gets them), or paced at 4x real time, waiting at most 3 s for a daemon to match
// (an unpermitted one never sees the daemon's readers).
std::vector<std::string> replayArgs(const std::string& bag, int domain, bool flow_controlled) {
  std::vector<std::string> args = {STLIO_REPLAY_PROGRAM, bag, "--domain", std::to_string(domain),
                                   "-q"};
  if (flow_controlled) {
    args.insert(args.end(), {"--fast", "--wait", "15"});
  } else {
    args.insert(args.end(), {"--rate", "4", "--wait", "3"});
  }
  return args;
}

struct Outcome {
  int replay_exit = -1, daemon_exit = -1, record_exit = -1;
  bool record_stopped_by_itself = false;  // it saw the daemon's "stopping" status
  std::string daemon_log, replay_log, record_log;
  DaemonCounts counts;
};

// In DIR: a secure stliod (the stliod identity of `pki`) on `domain`, a stlio-record with
// `record_xml` (none when empty) into DIR/rec, and one stlio-replay of `bag` with `replay_xml`;
// then SIGTERM to the daemon. Every wait is bounded.
Outcome runSecureDaemon(const std::string& dir, const std::string& pki, int domain,
                        const std::string& bag, const std::string& replay_xml,
                        bool replay_flow_controlled, const std::string& record_xml = "") {
  fs::create_directories(dir);
  const std::string sensor = run::test::sensorConfig("vlp16");
  const std::string config = stlio::test::writeDaemonConfig(dir, sensor, domain);
  Outcome o;
  std::unique_ptr<BackgroundProcess> recorder;
  if (!record_xml.empty())
    recorder = std::make_unique<BackgroundProcess>(
        std::vector<std::string>{STLIO_RECORD_PROGRAM, "--out", dir + "/rec", "--config", sensor,
                                 "--domain", std::to_string(domain)},
        dir + "/record.log", ddsConfig(record_xml));
  BackgroundProcess daemon({STLIO_DAEMON_PROGRAM, "--config", config}, dir + "/stliod.log",
                           ddsConfig(secureConfig(pki, "stliod")));
  {
    const bool ready =
        waitUntil([&] { return daemon.log().find("ready:") != std::string::npos; }, 20);
    INFO("stliod with DDS Security did not start:\n" << daemon.log());
    REQUIRE(ready);
  }
  BackgroundProcess replay(replayArgs(bag, domain, replay_flow_controlled), dir + "/replay.log",
                           ddsConfig(replay_xml));
  o.replay_exit = replay.wait(90);
  o.replay_log = replay.log();
  daemon.signal(SIGTERM);
  o.daemon_exit = daemon.wait(30);
  o.daemon_log = daemon.log();
  o.counts = stoppedCounts(o.daemon_log);
  if (recorder) {
    // A recorder that reads the daemon stops by itself after its last status ("stopping").
    o.record_stopped_by_itself = waitUntil([&] { return !recorder->running(); }, 5);
    recorder->signal(SIGTERM);
    o.record_exit = recorder->wait(30);
    o.record_log = recorder->log();
  }
  return o;
}

// The daemon heard nothing from a refused replay: no scan, no IMU sample.
void checkReplayRefused(const Outcome& o) {
  INFO("stliod log:\n" << o.daemon_log << "\nstlio-replay log:\n" << o.replay_log);
  CHECK(o.replay_exit == 0);  // it published into the void
  CHECK(o.replay_log.find("no daemon matched") != std::string::npos);
  CHECK(cloudsPublished(o.replay_log) > 10);
  CHECK(o.daemon_exit == 0);
  REQUIRE(o.counts.found);
  CHECK(o.counts.scans == 0);
  CHECK(o.counts.imu == 0);
}

// A permitted replay fed the daemon (every scan acknowledged: it got the daemon's labels) while
// a refused recorder got nothing of its outputs.
void checkRecorderRefused(const Outcome& o, const std::string& dir) {
  INFO("stliod log:\n"
       << o.daemon_log << "\nstlio-replay log:\n"
       << o.replay_log << "\nstlio-record log:\n"
       << o.record_log);
  CHECK(o.replay_exit == 0);
  CHECK(o.daemon_exit == 0);
  REQUIRE(o.counts.found);
  CHECK(o.counts.scans == cloudsPublished(o.replay_log));
  CHECK(o.counts.scans > 10);
  CHECK(io::readTum(dir + "/state/trajectory.tum").size() > 10);  // the daemon made odometry
  CHECK_FALSE(o.record_stopped_by_itself);  // it never saw the daemon's status
  CHECK(o.record_exit == 1);                // stlio-record: no odometry recorded
  CHECK(o.record_log.find(" 0 odometry") != std::string::npos);
  CHECK(recordedPoses(dir + "/rec").empty());
}

}  // namespace

TEST_CASE("DDS Security: stliod with a stlio-replay and a stlio-record of their own identities") {
  const int domain = 71;
  const std::string dir = caseDir("security_permitted");
  const std::string bag = run::test::simulate(dir, "vlp16", 5.0);
  const std::string pki = makePki(dir, "pki");
  const Outcome o = runSecureDaemon(dir + "/run", pki, domain, bag, secureConfig(pki, "replay"),
                                    true, secureConfig(pki, "client"));
  INFO("stliod log:\n"
       << o.daemon_log << "\nstlio-replay log:\n"
       << o.replay_log << "\nstlio-record log:\n"
       << o.record_log);
  CHECK(o.replay_exit == 0);  // flow-controlled: every scan acknowledged by the daemon's labels
  CHECK(o.replay_log.find("no daemon matched") == std::string::npos);
  CHECK(o.daemon_exit == 0);
  REQUIRE(o.counts.found);
  CHECK(o.counts.scans > 10);
  CHECK(o.counts.scans == cloudsPublished(o.replay_log));
  CHECK(o.counts.published == o.counts.scans);
  CHECK(o.counts.imu > 500);  // 200 Hz
  CHECK(o.record_stopped_by_itself);
  CHECK(o.record_exit == 0);
  // The recorder's poses are the daemon's own (it may have joined a few scans late).
  const std::vector<std::string> daemon_poses = run::test::lines(dir + "/run/state/trajectory.tum");
  const std::vector<std::string> recorded = run::test::lines(dir + "/run/rec/trajectory.tum");
  CHECK(recordedPoses(dir + "/run/rec").size() > 10);
  for (const std::string& line : recorded)
    CHECK(std::find(daemon_poses.begin(), daemon_poses.end(), line) != daemon_poses.end());
}

TEST_CASE("DDS Security: a replay and a recorder without credentials are refused") {
  const int domain = 72;
  const std::string dir = caseDir("security_no_credentials");
  const std::string bag = run::test::simulate(dir, "vlp16", 5.0);
  const std::string pki = makePki(dir, "pki");
  // The plain loopback config: no <Security>.
  checkReplayRefused(runSecureDaemon(dir + "/replay", pki, domain, bag, kPlainConfig, false));
  checkRecorderRefused(runSecureDaemon(dir + "/record", pki, domain, bag,
                                       secureConfig(pki, "replay"), true, kPlainConfig),
                       dir + "/record");
}

TEST_CASE("DDS Security: participants with certificates of another CA are refused") {
  const int domain = 73;
  const std::string dir = caseDir("security_other_ca");
  const std::string bag = run::test::simulate(dir, "vlp16", 5.0);
  const std::string pki = makePki(dir, "pki");
  // A second run of the script: the same participant names and documents, other CA keys. Its
  // participants trust their own CAs: the daemon refuses them in the authentication handshake.
  const std::string other = makePki(dir, "pki_other");
  checkReplayRefused(
      runSecureDaemon(dir + "/replay", pki, domain, bag, secureConfig(other, "replay"), false));
  checkRecorderRefused(
      runSecureDaemon(dir + "/record", pki, domain, bag, secureConfig(pki, "replay"), true,
                      secureConfig(other, "client")),
      dir + "/record");

  // The other CA's certificate and key with this PKI's CAs and permissions (same subject
  // name): refused at once, the participant is not even created.
  std::string xml = run::test::slurp(secureConfig(pki, "replay"));
  for (const char* file : {"/replay/cert.pem", "/replay/key.pem"}) {
    const std::string ours = "file:" + pki + file;
    const size_t at = xml.find(ours);
    REQUIRE(at != std::string::npos);
    xml.replace(at, ours.size(), "file:" + other + file);
  }
  const std::string mixed = dir + "/mixed_replay.xml";
  std::ofstream(mixed) << xml;
  BackgroundProcess replay(replayArgs(bag, domain, false), dir + "/mixed_replay.log",
                           ddsConfig(mixed));
  const int exit_code = replay.wait(30);
  const std::string log = replay.log();
  INFO("stlio-replay log (other CA's certificate, this CA):\n" << log);
  CHECK(exit_code == 1);
  CHECK(log.find("cannot join DDS domain") != std::string::npos);
  CHECK(cloudsPublished(log) == -1);
}
