// A few seconds of simulated street walk, end to end through the bag reader and the estimator.
#include <catch2/catch.hpp>

#include <filesystem>

#include "stlio/core/lio.hpp"
#include "stlio/eval/trajectory_metrics.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/imu_convert.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/sim/scenario.hpp"
#include "stlio/sim/simulator.hpp"

namespace fs = std::filesystem;
using namespace stlio;

namespace {

LioConfig configFor(const sim::Scenario& sc) {
  LioConfig c;
  c.body_T_lidar = sc.sensor.body_T_lidar;
  c.min_range = 0.5;
  c.max_range = 100;
  c.downsample_voxel = 0.5;
  c.gyro_noise = 2e-3;
  c.accel_noise = 2e-2;
  return c;
}

std::vector<ScanResult> runLio(const fs::path& bag, const LioConfig& config) {
  Lio lio(config);
  std::vector<ScanResult> out;
  io::BagHandlers h;
  h.imu = [&](const std::string&, int64_t, const io::ImuMessage& m) {
    lio.addImu(io::toImuSample(m, AccelUnit::kMetersPerSecondSquared));
    while (lio.ready()) out.push_back(lio.processNext());
  };
  h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
    lio.addScan(io::decodePointCloud2(m, {}));
    while (lio.ready()) out.push_back(lio.processNext());
  };
  io::BagReader(bag.string()).read({}, h);
  for (auto& r : lio.flush()) out.push_back(std::move(r));
  return out;
}

}  // namespace

TEST_CASE("a simulated street walk stays on the ground truth, reproducibly") {
  sim::Scenario sc = sim::parseScenario(sim::builtinScenarioYaml(), "builtin");
  sc.duration = 8;
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "lio_street";
  sim::SimOptions options;
  options.out_dir = dir.string();
  options.benchmark_frames = false;
  sim::runSimulation(sc, options);

  const std::vector<ScanResult> results = runLio(dir / "data.bag", configFor(sc));
  REQUIRE(results.size() == 80);
  eval::Trajectory est;
  for (const ScanResult& r : results) {
    REQUIRE(r.has_pose);
    CHECK(r.world_T_body.translation().allFinite());
    eval::Pose p;
    p.time = r.time;
    p.position = r.world_T_body.translation();
    p.orientation = Eigen::Quaterniond(r.world_T_body.linear());
    est.push_back(p);
  }
  eval::Trajectory gt;
  for (const auto& g : io::readTum((dir / "gt.tum").string()))
    gt.push_back({g.time, g.position, g.orientation});
  const eval::TrajectoryMetrics m = eval::evaluateTrajectory(gt, est, {});
  INFO("ATE " << m.ate.rmse << " m over " << m.path_length << " m");
  CHECK(m.matched == 80);
  CHECK(m.path_length > 5);
  CHECK(m.ate.rmse < 0.05 + 0.01 * m.path_length);

  // Bit-identical on a second run.
  const std::vector<ScanResult> again = runLio(dir / "data.bag", configFor(sc));
  REQUIRE(again.size() == results.size());
  for (size_t i = 0; i < results.size(); ++i) {
    CHECK(again[i].world_T_body.matrix() == results[i].world_T_body.matrix());
    CHECK(again[i].labels == results[i].labels);
  }
}
