// stlio-kiss: KISS-ICP (a LiDAR-only odometry, built from a checkout the user names:
// tools/bench/README.md) on the point clouds (PointCloud2 or Livox CustomMsg) of a ROS 1 bag,
// decoded as stlio-run decodes them, timed per scan. The comparison issue 9 asks for: the same
// scans, the same machine, the same allocator and instruction set.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <kiss_icp/pipeline/KissICP.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "stlio/io/bag.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/malloc_tuning.hpp"
#include "stlio/run/run_config.hpp"
#include "stlio/run/topic_selection.hpp"

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int run(const std::string& bag_path, const std::string& config_path, const std::string& out_dir,
        double voxel_size) {
  const stlio::run::RunConfig config = stlio::run::loadRunConfig(config_path);
  const stlio::io::BagReader bag(bag_path);
  const stlio::run::SelectedTopics topics =
      stlio::run::selectTopics(bag.topics(), "", config.input.points_topic, false);
  kiss_icp::pipeline::KISSConfig kiss;
  kiss.min_range = config.lio.min_range;  // the points stlio-run keeps
  kiss.max_range = config.lio.max_range;
  kiss.voxel_size = voxel_size > 0 ? voxel_size : kiss.max_range / 100.0;  // KISS-ICP's default
  kiss.deskew = true;
  kiss_icp::pipeline::KissICP odometry(kiss);

  std::filesystem::create_directories(out_dir);
  stlio::io::TumWriter trajectory(out_dir + "/trajectory.tum");
  std::ofstream timing(out_dir + "/timing.csv");
  timing << "stamp,total_ms,points\n";
  // KISS-ICP's poses are the LiDAR's at the end of each scan (it deskews to the last point), in
  // the first scan's LiDAR frame; written as the body's (IMU) pose, as stlio-run writes them.
  const Eigen::Isometry3d lidar_T_body = config.lio.body_T_lidar.inverse();
  std::vector<double> ms;
  std::vector<Eigen::Vector3d> frame;
  std::vector<double> stamps;
  const auto registerScan = [&](const stlio::Scan& scan) {
    frame.clear();
    stamps.clear();
    for (const stlio::ScanPoint& p : scan.points) {
      frame.emplace_back(p.x, p.y, p.z);
      stamps.push_back(p.time);
    }
    const auto start = std::chrono::steady_clock::now();
    odometry.RegisterFrame(frame, stamps);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    const Eigen::Isometry3d world_T_body(odometry.pose().matrix() * lidar_T_body.matrix());
    stlio::io::StampedPose pose;
    pose.time = scan.end_time;
    pose.position = world_T_body.translation();
    pose.orientation = Eigen::Quaterniond(world_T_body.linear()).normalized();
    trajectory.append(pose);
    char line[96];
    std::snprintf(line, sizeof line, "%.6f,%.4f,%zu\n", scan.end_time, ms.back(), frame.size());
    timing << line;
  };
  stlio::io::BagHandlers handlers;
  handlers.cloud = [&](const std::string&, int64_t, const stlio::io::PointCloud2Message& m) {
    registerScan(stlio::io::decodePointCloud2(m, config.input.decode, nullptr));
  };
  handlers.livox = [&](const std::string&, int64_t, const stlio::io::LivoxCustomMessage& m) {
    registerScan(stlio::io::decodeLivoxCustom(m, nullptr));
  };
  bag.read({topics.points}, handlers);
  trajectory.close();
  if (!timing) throw std::runtime_error("cannot write " + out_dir + "/timing.csv");
  std::printf("stlio-kiss: %zu scans, ms per scan median %.2f, p95 %.2f, max %.2f (voxel %.2f m)\n",
              ms.size(), percentile(ms, 0.5), percentile(ms, 0.95),
              ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()), kiss.voxel_size);
  return ms.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  stlio::run::keepFreedMemoryForReuse();  // as stlio-run: the same allocator, tuned the same
  CLI::App app{
      "stlio-kiss: KISS-ICP on a bag's point clouds, timed per scan (tools/bench/README.md)"};
  std::string bag, config, out;
  double voxel = 0;
  app.add_option("BAG", bag,
                 "input ROS 1 bag with a sensor_msgs/PointCloud2 or Livox CustomMsg topic")
      ->required();
  app.add_option("--config", config,
                 "sensor config YAML (config/sensors/*.yaml): decoding, range limits, the "
                 "LiDAR's extrinsic")
      ->required();
  app.add_option("--out", out, "output folder: trajectory.tum (body poses), timing.csv")
      ->required();
  app.add_option("--voxel-size", voxel, "KISS-ICP's voxel size, m (default: max_range / 100)");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(bag, config, out, voxel);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stlio-kiss: %s\n", e.what());
    return 1;
  }
}
