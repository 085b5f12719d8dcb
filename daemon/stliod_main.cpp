// stliod: the LiDAR-inertial odometry daemon. Subscribes to IMU and point clouds on DDS, runs the
// pipeline (stlio/daemon/pipeline.hpp) and publishes odometry, labels, map deltas, snapshots and
// status. SIGTERM / SIGINT: drain, write the state files, exit 0. SIGHUP: reload what can be
// reloaded safely. Under systemd (Type=notify): READY, WATCHDOG, STATUS and STOPPING.
#include <systemd/sd-daemon.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>

#include "stlio/daemon/daemon_config.hpp"
#include "stlio/daemon/dds_publisher.hpp"
#include "stlio/daemon/pipeline.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/run/malloc_tuning.hpp"

namespace {

using namespace stlio;

// One write per line: the pipeline's input checks log from two threads.
void log(const std::string& text) { std::cerr << ("stliod: " + text + "\n") << std::flush; }

daemon::PipelineConfig pipelineConfig(const daemon::DaemonConfig& c) {
  daemon::PipelineConfig p;
  p.lio = c.sensor.lio;
  p.decode = c.sensor.input.decode;
  p.accel_unit = c.sensor.input.accel_unit;
  p.limits = c.sensor.input.limits;
  p.log = log;
  p.imu_queue = static_cast<size_t>(c.queues.imu);
  p.cloud_queue = static_cast<size_t>(c.queues.clouds);
  p.scan_queue = static_cast<size_t>(c.queues.scans);
  p.output_queue = static_cast<size_t>(c.queues.outputs);
  p.max_lag = c.max_lag;
  p.status_period = c.status_period;
  return p;
}

dds::TopicQos inputQos(const daemon::DdsConfig& d) {
  dds::TopicQos q = d.input_reliable ? dds::reliableQos(d.input_depth) : dds::sensorDataQos();
  q.depth = d.input_depth;
  return q;
}

std::string mb(uint64_t bytes) {
  return std::to_string(
      static_cast<uint64_t>(std::llround(static_cast<double>(bytes) / 1048576.0)));
}

std::string statusLine(const daemon::Pipeline::Counters& c, const daemon::DdsPublisher& p) {
  return "scans " + std::to_string(c.scans_received) + " received, " +
         std::to_string(c.scans_published) + " published, " + std::to_string(c.scans_dropped) +
         " dropped, " + std::to_string(c.scans_rejected) + " rejected; IMU " +
         std::to_string(c.imu_received) + " (" + std::to_string(c.imu_rejected) +
         " rejected); memory MB: process " + mb(c.process_rss_bytes) + ", heap in use " +
         mb(c.heap_in_use_bytes) + ", long-term map " + mb(c.long_term_map_bytes) +
         ", temporal window " + mb(c.temporal_window_bytes) + ", static map " +
         mb(c.static_map_bytes) + ", static map copy " + mb(p.mapCopyBytes()) + "; map snapshots " +
         std::to_string(p.snapshotsPublished());
}

void reload(const std::string& path, daemon::DaemonConfig& current, daemon::Pipeline& pipeline) {
  try {
    const daemon::DaemonConfig fresh = daemon::loadDaemonConfig(path);
    current.status_period = fresh.status_period;
    current.max_lag = fresh.max_lag;
    pipeline.setStatusPeriod(fresh.status_period);
    pipeline.setMaxLag(fresh.max_lag);
    log("SIGHUP: reloaded " + path + " (status_period " + std::to_string(fresh.status_period) +
        " s, max_lag " + std::to_string(fresh.max_lag) +
        " s); sensor, DDS, queue and map settings take effect at the next start");
  } catch (const std::exception& e) {
    log("SIGHUP: kept the running config, the new one is invalid: " + std::string(e.what()));
  }
}

int serve(const std::string& config_path, daemon::DaemonConfig config) {
  // Signals go to this thread only (sigtimedwait below); every thread created later, Cyclone's
  // included, inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  dds::Participant participant(config.dds.domain);
  daemon::DdsPublisher publisher(participant, config);
  daemon::Pipeline pipeline(pipelineConfig(config), publisher);
  {
    const dds::TopicQos qos = inputQos(config.dds);
    dds::Reader<io::ImuMessage> imu(participant, config.dds.topics.imu, qos,
                                    [&](io::ImuMessage&& m) { pipeline.pushImu(std::move(m)); });
    dds::PointsReader points(
        participant, config.dds.topics.points, qos, config.dds.points_type,
        [&](io::PointCloud2Message&& m) { pipeline.pushCloud(std::move(m)); },
        [&](io::LivoxCustomMessage&& m) { pipeline.pushLivox(std::move(m)); });
    log("ready: domain " + std::to_string(config.dds.domain) + ", IMU on " + config.dds.topics.imu +
        ", points on " + config.dds.topics.points + " (" + dds::toString(config.dds.points_type) +
        "), sensor " + config.sensor_path);
    sd_notify(0, "READY=1\nSTATUS=waiting for data");

    uint64_t watchdog_usec = 0;
    const bool watchdog = sd_watchdog_enabled(0, &watchdog_usec) > 0;
    const double stale_limit = watchdog ? watchdog_usec * 1e-6 / 2 : 0;
    timespec timeout{0, 200000000};
    int received = 0;
    for (;;) {
      received = sigtimedwait(&signals, nullptr, &timeout);
      if (received == SIGTERM || received == SIGINT) break;
      if (received == SIGHUP) {
        sd_notify(0, "RELOADING=1");
        reload(config_path, config, pipeline);
        sd_notify(0, "READY=1");
      }
      // A stage stuck for half the watchdog interval stops the pings: systemd restarts us.
      if (watchdog && pipeline.stalestStageSeconds() < stale_limit) sd_notify(0, "WATCHDOG=1");
      sd_notify(0, ("STATUS=" + statusLine(pipeline.counters(), publisher)).c_str());
    }
    log(std::string("stopping on ") + (received == SIGTERM ? "SIGTERM" : "SIGINT") +
        ": draining the queues");
    sd_notify(0, "STOPPING=1");
  }  // readers deleted: no more input
  pipeline.stop();
  log("stopped: " + statusLine(pipeline.counters(), publisher));
  if (!config.state_dir.empty()) {
    publisher.writeStateFiles();
    log("wrote " + config.state_dir + "/static_map.pcd and trajectory.tum");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  stlio::run::keepFreedMemoryForReuse();
  CLI::App app{"stliod: dynamic-aware LiDAR-inertial odometry daemon on DDS"};
  std::string config_path, state_dir;
  int domain = -1;
  app.add_option("--config,-c", config_path, "daemon YAML (see daemon/README.md)")->required();
  app.add_option("--state-dir", state_dir, "overrides state_dir: where SIGTERM writes the map");
  app.add_option("--domain", domain, "overrides dds.domain")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);
  daemon::DaemonConfig config;
  try {
    config = daemon::loadDaemonConfig(config_path);
  } catch (const std::exception& e) {
    log(std::string("config error: ") + e.what());
    return 2;
  }
  if (!state_dir.empty()) config.state_dir = state_dir;
  if (domain >= 0) config.dds.domain = static_cast<uint32_t>(domain);
  try {
    return serve(config_path, config);
  } catch (const std::exception& e) {
    log(std::string("error: ") + e.what());
    sd_notify(0, ("STATUS=failed: " + std::string(e.what())).c_str());
    return 1;
  }
}
