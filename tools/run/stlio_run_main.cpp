// stlio-run: the offline runner. One ROS 1 bag through the estimator into an output folder
// (trajectory.tum, outputs.bag, timing.csv, summary.json), as DESIGN.md specifies.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>

#include <tbb/global_control.h>

#include "stlio/run/malloc_tuning.hpp"
#include "stlio/run/runner.hpp"

namespace {

constexpr int kFailure = 1;
constexpr int kUsage = 2;

const char* const kDescription =
    "stlio-run: LiDAR-inertial odometry of a ROS 1 bag, offline.\n"
    "  stlio-run BAG --config FILE --out DIR [--imu-topic T] [--points-topic T]\n"
    "            [--dynamic-mode off|sequential|joint] [--poses GT.tum] [--quiet]\n"
    "  stlio-run FRAMES_DIR --config FILE --out DIR [--frame-period S]\n"
    "With --poses (or a folder of benchmark frames, pcd/NNNNNN.pcd in the world frame with the\n"
    "sensor pose in VIEWPOINT), the given poses replace the estimator: no IMU, no registration;\n"
    "the dynamic detection and the static map run as usual (the mapping benchmark).\n"
    "Reads the IMU and point-cloud topics in bag time order, runs the estimator as it would run\n"
    "live, and writes DIR (created if missing):\n"
    "  trajectory.tum  one line per scan with a pose: t x y z qx qy qz qw, body (IMU) pose in\n"
    "                  the world at the scan's last point\n"
    "  outputs.bag     /stlio/labels: one sensor_msgs/PointCloud2 per input scan, stamp and\n"
    "                  frame of the input, its points in input order (x y z float32, label uint8:\n"
    "                  0 STATIC 1 DYNAMIC 2 UNRELIABLE 3 FILTERED); /stlio/odometry:\n"
    "                  nav_msgs/Odometry per scan with a pose\n"
    "  static_map.pcd  the static map (world frame, point level): the benchmark's cleaned map\n"
    "  timing.csv      per scan: ms per estimator stage and counters\n"
    "  summary.json    counts, topics, effective config, timing statistics, errors\n"
    "Files are written as NAME.part and renamed when complete. trajectory.tum and outputs.bag\n"
    "are identical for identical input; timing.csv and summary.json carry wall-clock timings.\n"
    "Topics: --imu-topic / --points-topic, else the config's input.imu_topic / points_topic,\n"
    "else the bag's only sensor_msgs/Imu and only PointCloud2 / livox CustomMsg topic.\n"
    "Sensor configs: config/sensors/*.yaml, keys in config/sensors/README.md.\n"
    "Exit status: 0 ok, 1 failure (bad input or config, no IMU or cloud topic, the estimator\n"
    "never initialised: see summary.json), 2 usage error.";

}  // namespace

int main(int argc, char** argv) {
  stlio::run::keepFreedMemoryForReuse();
  CLI::App app{kDescription};
  stlio::run::RunOptions options;
  bool quiet = false;
  app.add_option("BAG", options.bag,
                 "input ROS 1 bag (sensor_msgs/Imu + point clouds), or a folder of benchmark "
                 "frames (FOLDER/pcd/*.pcd or FOLDER/*.pcd, taken in name order)")
      ->required();
  app.add_option("--config", options.config_path,
                 "sensor config YAML (config/sensors/*.yaml; keys in config/sensors/README.md)")
      ->required();
  app.add_option("--out", options.out_dir, "output folder, created if missing")->required();
  app.add_option("--imu-topic", options.imu_topic,
                 "IMU topic (sensor_msgs/Imu); overrides input.imu_topic");
  app.add_option("--points-topic", options.points_topic,
                 "point-cloud topic (sensor_msgs/PointCloud2, livox_ros_driver(2)/CustomMsg); "
                 "overrides input.points_topic");
  app.add_option("--dynamic-mode", options.dynamic_mode,
                 "off, sequential or joint: how moving objects are kept out of the registration; "
                 "overrides dynamic.mode")
      ->check(CLI::IsMember({"off", "sequential", "joint"}));
  app.add_option("--poses", options.poses_path,
                 "TUM file (t x y z qx qy qz qw) of body (IMU) poses in the world, e.g. the "
                 "simulator's gt.tum: used instead of the estimator, interpolated at every point's "
                 "time; scans it does not cover get no pose (all FILTERED)");
  app.add_option("--frame-period", options.frame_period,
                 "s between benchmark frames (frame i is stamped 1 + i x period s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  int threads = 0;
  app.add_option("--threads", threads,
                 "worker threads of the estimator (TBB); 0 = one per core. The output does not "
                 "depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--quiet,-q", quiet,
               "no progress bar, no notes and no closing line; warnings and errors still go to "
               "stderr (the bar is drawn only when stderr is a terminal)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kUsage;
  }
  options.quiet = quiet;
  // Caps every TBB parallel loop of the estimator for the whole run.
  std::optional<tbb::global_control> thread_cap;
  if (threads > 0) thread_cap.emplace(tbb::global_control::max_allowed_parallelism, threads);
  options.progress = !quiet && ::isatty(STDERR_FILENO) == 1;
  options.log = &std::cerr;

  try {
    const stlio::run::RunSummary s = stlio::run::runBag(options);
    if (!s.error.empty()) {
      std::cerr << "stlio-run: error: " << s.error << " (outputs written to " << options.out_dir
                << ", details in summary.json)\n";
      return kFailure;
    }
    if (!quiet) {
      std::cerr << "stlio-run: " << s.scans_in << " scans (" << s.scans_with_pose
                << " with a pose, " << s.scans_without_pose << " without, " << s.decode_errors
                << " undecodable), " << s.imu_samples << " IMU samples in " << s.wall_seconds
                << " s -> " << options.out_dir << '\n';
    }
  } catch (const std::exception& e) {
    std::cerr << "stlio-run: error: " << e.what() << '\n';
    return kFailure;
  }
  return 0;
}
