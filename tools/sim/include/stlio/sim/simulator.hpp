#pragma once
// Runs a scenario and writes its output folder:
//   data.bag       IMU + point clouds as the real drivers publish them
//   gt.tum         body (IMU) pose in the world at the IMU rate and at every scan's last point
//   gt_labels.bag  /gt/labels: per published point, label + object id, in the cloud's order
//   gt_imu_bias.csv  the true gyro / accel biases over time
//   pcd/NNNNNN.pcd + gt_cloud.pcd  the static-map benchmark frame format (world frame)
//   scenario.yaml, sim_summary.json
#include <cstdint>
#include <functional>
#include <string>

#include "stlio/sim/scenario.hpp"

namespace stlio::sim {

struct SimOptions {
  std::string out_dir;
  std::string scenario_text;     // copied to out_dir/scenario.yaml when not empty
  bool benchmark_frames = true;  // pcd/ frames and gt_cloud.pcd
  int threads = 2;
};

struct SimSummary {
  uint64_t scans = 0;
  uint64_t imu_samples = 0;
  uint64_t rays = 0;
  uint64_t published_points = 0;  // points in the published clouds (NaN non-returns included)
  uint64_t returned_points = 0;
  uint64_t dynamic_points = 0;  // returns from moving objects
  double path_length = 0;
  double seconds = 0;  // wall-clock generation time
  double pointsPerScan() const { return scans ? double(published_points) / scans : 0; }
  double dynamicShare() const {
    return returned_points ? double(dynamic_points) / returned_points : 0;
  }
};

// progress(fraction) is called after every scan written. Throws std::runtime_error on I/O errors.
SimSummary runSimulation(const Scenario& scenario, const SimOptions& options,
                         const std::function<void(double)>& progress = {});

std::string summaryJson(const Scenario& scenario, const SimSummary& summary);

}  // namespace stlio::sim
