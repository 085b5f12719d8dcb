#pragma once
// Simulated recordings and run folders for the end-to-end tests, each test case in its own
// folder under STLIO_TEST_DATA_DIR (ctest may run the cases in parallel processes).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::run::test {

// Simulates config/scenarios/street_walk.yaml (2 s stationary start) for `duration` s with the
// given sensor model into DIR/sim and returns DIR/sim/data.bag.
std::string simulate(const std::string& dir, const std::string& model, double duration);
// The same, also writing the benchmark frames (DIR/sim/pcd/, DIR/sim/gt_cloud.pcd).
std::string simulateWithFrames(const std::string& dir, const std::string& model, double duration);
// The same for config/scenarios/NAME.yaml with its own sensor.
std::string simulateScenario(const std::string& dir, const std::string& name, double duration);

std::string sensorConfig(const std::string& model);  // config/sensors/MODEL.yaml

// The input clouds of a bag (PointCloud2 as they are, Livox CustomMsg as their x y z), and the
// label clouds / odometry of an outputs.bag, in bag order.
struct InputCloud {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::vector<float> xyz;  // 3 per point, input order
};
std::vector<InputCloud> readInputClouds(const std::string& bag);
std::vector<io::PointCloud2Message> readLabelClouds(const std::string& outputs_bag);
std::vector<io::OdometryMessage> readOdometry(const std::string& outputs_bag);

std::string slurp(const std::string& path);
std::vector<std::string> lines(const std::string& path);

}  // namespace stlio::run::test
