// stliod as systemd sees it: READY / WATCHDOG / STATUS / STOPPING on $NOTIFY_SOCKET, SIGHUP
// reloads, a bad config is refused at start with the key named.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../dds/dds_test_helpers.hpp"
#include "../eval/run_program.hpp"
#include "background_process.hpp"
#include "daemon_test_setup.hpp"

namespace fs = std::filesystem;
using stlio::test::BackgroundProcess;
using stlio::test::caseDir;
using stlio::test::waitUntil;

namespace {

// The receiving end of sd_notify: a unix datagram socket, as systemd's.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fs::remove(path);
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path.copy(addr.sun_path, sizeof addr.sun_path - 1);
    REQUIRE(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  }
  ~NotifySocket() {
    close(fd_);
    fs::remove(path_);
  }
  // Every datagram received so far, appended to `text`.
  const std::string& poll() {
    char buffer[4096];
    for (;;) {
      const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      text_.append(buffer, static_cast<size_t>(n)).push_back('\n');
    }
    return text_;
  }

 private:
  std::string path_, text_;
  int fd_ = -1;
};

std::string sensor() { return std::string(STLIO_SOURCE_DIR) + "/config/sensors/vlp16.yaml"; }

}  // namespace

TEST_CASE("under systemd stliod notifies READY, WATCHDOG, STATUS, RELOADING and STOPPING") {
  const std::string dir = caseDir("notify");
  const std::string config = stlio::test::writeDaemonConfig(dir, sensor(), 64);
  NotifySocket notify(dir + "/notify.sock");
  setenv("NOTIFY_SOCKET", (dir + "/notify.sock").c_str(), 1);
  setenv("WATCHDOG_USEC", "1000000", 1);  // 1 s: pings every 200 ms
  BackgroundProcess daemon({STLIO_DAEMON_PROGRAM, "--config", config}, dir + "/stliod.log");
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  REQUIRE(waitUntil([&] { return notify.poll().find("READY=1") != std::string::npos; }, 10));
  CHECK(waitUntil([&] { return notify.poll().find("WATCHDOG=1") != std::string::npos; }, 5));
  CHECK(notify.poll().find("STATUS=") != std::string::npos);
  daemon.signal(SIGHUP);
  CHECK(waitUntil([&] { return notify.poll().find("RELOADING=1") != std::string::npos; }, 5));
  CHECK(waitUntil([&] { return daemon.log().find("SIGHUP: reloaded") != std::string::npos; }, 5));
  daemon.signal(SIGTERM);
  CHECK(daemon.wait() == 0);
  CHECK(notify.poll().find("STOPPING=1") != std::string::npos);
  // No data came: the state files are still written, empty but valid.
  CHECK(fs::exists(dir + "/state/static_map.pcd"));
  CHECK(fs::exists(dir + "/state/trajectory.tum"));
  CHECK_FALSE(fs::exists(dir + "/state/static_map.pcd.part"));
}

TEST_CASE("SIGHUP with a broken config keeps the running one") {
  const std::string dir = caseDir("bad_reload");
  const std::string config = stlio::test::writeDaemonConfig(dir, sensor(), 65);
  BackgroundProcess daemon({STLIO_DAEMON_PROGRAM, "--config", config}, dir + "/stliod.log");
  REQUIRE(waitUntil([&] { return daemon.log().find("ready:") != std::string::npos; }, 10));
  std::ofstream(config, std::ios::app) << "status_period: -1\n";
  daemon.signal(SIGHUP);
  CHECK(waitUntil([&] { return daemon.log().find("kept the running config") != std::string::npos; },
                  5));
  CHECK(daemon.log().find("status_period") != std::string::npos);
  CHECK(daemon.running());
  daemon.signal(SIGINT);
  CHECK(daemon.wait() == 0);
}

TEST_CASE("stliod refuses a bad config at start, naming the key, with exit status 2") {
  const std::string dir = caseDir("bad_config");
  const std::string config =
      stlio::test::writeDaemonConfig(dir, sensor(), 66, "queues:\n  scanz: 3\n");
  const auto r = stlio::eval::test::runProgram({STLIO_DAEMON_PROGRAM, "--config", config}, dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("scanz") != std::string::npos);
}

TEST_CASE("stliod refuses a state folder it cannot write to, at start, naming it") {
  const std::string dir = caseDir("bad_state_dir");
  const std::string config = stlio::test::writeDaemonConfig(dir, sensor(), 79);
  std::ofstream(dir + "/a_file") << "not a folder\n";
  const auto r = stlio::eval::test::runProgram(
      {STLIO_DAEMON_PROGRAM, "--config", config, "--state-dir", dir + "/a_file/state"}, dir);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find(dir + "/a_file/state") != std::string::npos);
  CHECK(r.err.find("ready:") == std::string::npos);  // before any input was taken
}
