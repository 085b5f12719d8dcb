// stliod's YAML: defaults, the sensor path relative to the file, and errors that name the key.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "stlio/daemon/daemon_config.hpp"

using namespace stlio;
namespace fs = std::filesystem;

namespace {

std::string writeConfig(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "daemon_config";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string sensor() { return std::string(STLIO_SOURCE_DIR) + "/config/sensors/vlp16.yaml"; }

}  // namespace

TEST_CASE("the shipped daemon configs load, with the documented defaults") {
  const daemon::DaemonConfig c =
      daemon::loadDaemonConfig(std::string(STLIO_SOURCE_DIR) + "/config/stliod.yaml");
  CHECK(fs::equivalent(c.sensor_path, sensor()));
  CHECK(c.dds.domain == 0);
  CHECK_FALSE(c.dds.input_reliable);
  CHECK(c.dds.topics.imu == "rt/imu");
  CHECK(c.dds.topics.points == "rt/points");
  CHECK(c.dds.topics.odometry == "rt/stlio/odometry");
  CHECK(c.queues.scans == 4);
  CHECK(c.max_lag == 0.5);
  CHECK(c.status_period == 1.0);
  CHECK(c.state_dir.empty());
  const daemon::DaemonConfig demo =
      daemon::loadDaemonConfig(std::string(STLIO_SOURCE_DIR) + "/config/demo/stliod.yaml");
  CHECK(demo.dds.input_reliable);
  CHECK(demo.dds.domain == 42);
}

TEST_CASE("a minimal daemon config needs only the sensor") {
  const daemon::DaemonConfig c =
      daemon::loadDaemonConfig(writeConfig("minimal.yaml", "sensor: " + sensor() + "\n"));
  CHECK(c.dds.topics.status == "rt/stlio/status");
  CHECK(c.queues.imu == 8192);
  CHECK(c.delta_history == 200);
  CHECK(c.sensor.lio.downsample_voxel > 0);
  CHECK_FALSE(c.memory_release_period.has_value());  // the allocator's own period
}

TEST_CASE("the memory release period is read, 0 allowed, negative refused") {
  using Catch::Contains;
  const auto load = [](const std::string& name, const std::string& value) {
    return daemon::loadDaemonConfig(
        writeConfig(name, "sensor: " + sensor() + "\nmemory_release_period: " + value + "\n"));
  };
  CHECK(load("release10.yaml", "10").memory_release_period == 10.0);
  CHECK(load("release0.yaml", "0").memory_release_period == 0.0);
  CHECK_THROWS_WITH(load("release-1.yaml", "-1"), Contains("memory_release_period"));
  CHECK_THROWS_WITH(load("releasex.yaml", "soon"), Contains("memory_release_period"));
}

TEST_CASE("daemon config errors name the key") {
  using Catch::Contains;
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(writeConfig("none.yaml", "dds:\n  domain: 1\n")),
                    Contains("sensor"));
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(
                        writeConfig("typo.yaml", "sensor: " + sensor() + "\nstatus_perod: 1\n")),
                    Contains("status_perod"));
  CHECK_THROWS_WITH(
      daemon::loadDaemonConfig(writeConfig(
          "reliability.yaml", "sensor: " + sensor() + "\ndds:\n  input_reliability: sure\n")),
      Contains("input_reliability") && Contains("sure"));
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(writeConfig(
                        "domain.yaml", "sensor: " + sensor() + "\ndds:\n  domain: 300\n")),
                    Contains("domain"));
  CHECK_THROWS_WITH(
      daemon::loadDaemonConfig(
          writeConfig("topic.yaml", "sensor: " + sensor() + "\ndds:\n  topics:\n    imu: \"\"\n")),
      Contains("imu") && Contains("empty"));
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(writeConfig(
                        "queue.yaml", "sensor: " + sensor() + "\nqueues:\n  scans: 0\n")),
                    Contains("scans"));
  CHECK_THROWS_WITH(
      daemon::loadDaemonConfig(writeConfig("nosensor.yaml", "sensor: missing.yaml\n")),
      Contains("missing.yaml"));
  CHECK_THROWS_WITH(daemon::loadDaemonConfig("/nonexistent/stliod.yaml"),
                    Contains("/nonexistent/stliod.yaml"));
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(writeConfig("list.yaml", "- a\n- b\n")),
                    Contains("map"));
  // Not regular files: refused at once, not read (/dev/zero would never end).
  CHECK_THROWS_WITH(daemon::loadDaemonConfig("/dev/zero"),
                    Contains("/dev/zero") && Contains("not a regular file"));
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(writeConfig("zero.yaml", "sensor: /dev/zero\n")),
                    Contains("/dev/zero") && Contains("not a regular file"));
  const fs::path folder = fs::path(writeConfig("x.yaml", "")).parent_path();
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(folder.string()), Contains("not a regular file"));
  const std::string big =
      writeConfig("big.yaml", "sensor: " + sensor() + "\n" + std::string(2 << 20, '#') + "\n");
  CHECK_THROWS_WITH(daemon::loadDaemonConfig(big), Contains("1 MB"));
}

TEST_CASE("every driver config of config/drivers loads, with its points type and topics") {
  const fs::path dir = fs::path(STLIO_SOURCE_DIR) / "config/drivers";
  int count = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    const daemon::DaemonConfig c = daemon::loadDaemonConfig(e.path().string());
    CHECK(c.dds.topics.points.rfind("rt/", 0) == 0);
    CHECK(c.dds.topics.imu.rfind("rt/", 0) == 0);
    CHECK_FALSE(c.dds.input_reliable);  // drivers publish BEST_EFFORT
    if (e.path().filename().string().rfind("livox", 0) == 0) {
      CHECK(c.dds.points_type != dds::PointsType::kPointCloud2);
      CHECK(c.sensor.input.accel_unit == AccelUnit::kStandardGravity);
    } else {
      CHECK(c.dds.points_type == dds::PointsType::kPointCloud2);
    }
    ++count;
  }
  CHECK(count == 5);
}
