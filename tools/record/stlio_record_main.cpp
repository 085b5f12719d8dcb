// stlio-record --out DIR: the daemon's outputs from DDS into stlio-run's output folder.
#include <CLI/CLI.hpp>
#include <iostream>

#include "record.hpp"

int main(int argc, char** argv) {
  stlio::record::RecordOptions o;
  CLI::App app{"stlio-record: write the daemon's DDS outputs as an stlio-run output folder"};
  app.add_option("--out,-o", o.out_dir, "output folder")->required();
  app.add_option("--config", o.config_path, "sensor YAML (frame ids, summary.json)");
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--points-topic", o.points_topic, "input clouds")->capture_default_str();
  app.add_option("--points-type", o.points_type,
                 "the input clouds' type: pointcloud2, livox_ros_driver2, livox_interfaces")
      ->capture_default_str();
  app.add_option("--labels-topic", o.labels_topic)->capture_default_str();
  app.add_option("--odometry-topic", o.odometry_topic)->capture_default_str();
  app.add_option("--map-delta-topic", o.map_delta_topic)->capture_default_str();
  app.add_option("--map-snapshot-topic", o.map_snapshot_topic)->capture_default_str();
  app.add_option("--status-topic", o.status_topic)->capture_default_str();
  app.add_option("--idle-timeout", o.idle_timeout,
                 "s without messages before finishing (0: wait for the daemon to stop)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stats", o.stats_path,
                 "JSON of the daemon's live figures: latency, drops, odometry gaps");
  app.add_flag("--mcap", o.mcap, "also write DIR/outputs.mcap (ROS 2 bag of the same topics)");
  CLI11_PARSE(app, argc, argv);
  o.log = &std::cerr;
  try {
    const stlio::record::RecordCounts c = stlio::record::record(o);
    std::cerr << "stlio-record: " << c.scans << " scans, " << c.odometry << " odometry, "
              << c.deltas << " map deltas ("
              << (c.map_synchronised ? "map complete" : "map incomplete") << "), " << c.gaps
              << " gaps, " << c.inputs_missing << " scans without input cloud; daemon dropped "
              << c.daemon_dropped << "; latency arrival->odometry p50 " << c.latency_p50_ms
              << " ms, p99 " << c.latency_p99_ms << " ms, max " << c.latency_max_ms << " ms\n";
    return c.odometry > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "stlio-record: error: " << e.what() << '\n';
    return 1;
  }
}
