#include "stlio/daemon/daemon_config.hpp"

#include <filesystem>

#include "stlio/yaml/strict_map.hpp"

namespace stlio::daemon {
namespace {

using run::ConfigError;
using yaml::StrictMap;

std::string topic(StrictMap& m, const std::string& key, const std::string& fallback) {
  const std::string t = m.text(key, fallback);
  if (t.empty()) throw ConfigError(m.where(key) + ": must not be empty");
  return t;
}

void readDds(StrictMap m, DdsConfig& d) {
  d.domain = static_cast<uint32_t>(m.integer("domain", static_cast<int>(d.domain), 0, 232));
  const std::string reliability =
      m.text("input_reliability", d.input_reliable ? "reliable" : "best_effort");
  if (reliability != "reliable" && reliability != "best_effort")
    throw ConfigError(m.where("input_reliability") + ": '" + reliability +
                      "' is not best_effort or reliable");
  d.input_reliable = reliability == "reliable";
  d.input_depth = m.integer("input_depth", d.input_depth, 1, 10000);
  const std::string points_type = m.text("points_type", dds::toString(d.points_type));
  try {
    d.points_type = dds::parsePointsType(points_type);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(m.where("points_type") + ": " + e.what());
  }
  StrictMap t = m.child("topics");
  Topics& n = d.topics;
  n.imu = topic(t, "imu", n.imu);
  n.points = topic(t, "points", n.points);
  n.odometry = topic(t, "odometry", n.odometry);
  n.labels = topic(t, "labels", n.labels);
  n.map_delta = topic(t, "map_delta", n.map_delta);
  n.map_snapshot = topic(t, "map_snapshot", n.map_snapshot);
  n.status = topic(t, "status", n.status);
  t.finish();
  m.finish();
}

void readQueues(StrictMap m, QueueConfig& q) {
  q.imu = m.integer("imu", q.imu, 64, 1 << 20);
  q.clouds = m.integer("clouds", q.clouds, 1, 1024);
  q.scans = m.integer("scans", q.scans, 1, 1024);
  q.outputs = m.integer("outputs", q.outputs, 1, 4096);
  m.finish();
}

}  // namespace

DaemonConfig parseDaemonConfig(const std::string& yaml_text, const std::string& origin,
                               const SensorLoader& load_sensor) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(origin + ": expected a map of settings");
  StrictMap m(root, "");
  DaemonConfig c;
  const std::string sensor = m.text("sensor", "");
  if (sensor.empty()) throw ConfigError(origin + ": sensor: the sensor YAML is required");
  const std::filesystem::path base = std::filesystem::path(origin).parent_path();
  const std::filesystem::path sensor_path(sensor);
  c.sensor_path = (sensor_path.is_absolute() ? sensor_path : base / sensor_path).string();
  c.sensor = load_sensor(c.sensor_path);
  readDds(m.child("dds"), c.dds);
  readQueues(m.child("queues"), c.queues);
  c.max_lag = m.positive("max_lag", c.max_lag);
  c.status_period = m.positive("status_period", c.status_period);
  c.snapshot_period = m.positive("snapshot_period", c.snapshot_period);
  c.delta_history = m.integer("delta_history", c.delta_history, 1, 100000);
  if (m.has("memory_release_period"))
    c.memory_release_period = m.nonNegative("memory_release_period", 0.0);
  c.state_dir = m.text("state_dir", c.state_dir);
  try {
    m.finish();
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  return c;
}

DaemonConfig loadDaemonConfig(const std::string& path) {
  return parseDaemonConfig(run::readConfigFile(path, "daemon config"), path);
}

}  // namespace stlio::daemon
