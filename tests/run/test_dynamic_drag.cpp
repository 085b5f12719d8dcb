// The failure the dynamic-aware registration exists for, end to end: in a bare tunnel a truck
// holds station ahead of the sensor, filling the view of a forward-looking Livox. Registered as
// static (mode off), it holds the estimate back; classified as moving (joint), it is left out
// and the wall fixtures carry the pose.
#include <catch2/catch.hpp>

#include <filesystem>

#include "run_test_data.hpp"
#include "stlio/eval/trajectory_metrics.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/runner.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using namespace stlio::run::test;

namespace {

eval::Trajectory loadTum(const fs::path& path) {
  eval::Trajectory t;
  for (const auto& p : io::readTum(path.string())) t.push_back({p.time, p.position, p.orientation});
  return t;
}

eval::TrajectoryMetrics runMode(const std::string& bag, const fs::path& dir,
                                const std::string& mode) {
  run::RunOptions o;
  o.bag = bag;
  o.config_path = sensorConfig("avia");
  o.out_dir = (dir / mode).string();
  o.dynamic_mode = mode;
  const run::RunSummary s = run::runBag(o);
  REQUIRE(s.error.empty());
  return eval::evaluateTrajectory(loadTum(dir / "sim" / "gt.tum"),
                                  loadTum(dir / mode / "trajectory.tum"), {});
}

}  // namespace

TEST_CASE("a truck holding station in a tunnel drags the static estimate, not the joint one") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "drag";
  const std::string bag = simulateScenario(dir.string(), "tunnel_traffic", 30);
  const eval::TrajectoryMetrics off = runMode(bag, dir, "off");
  const eval::TrajectoryMetrics joint = runMode(bag, dir, "joint");
  INFO("ATE off " << off.ate.rmse << " m, joint " << joint.ate.rmse << " m over "
                  << joint.path_length << " m");
  REQUIRE(joint.path_length > 200);
  CHECK(joint.ate.rmse < 0.005 * joint.path_length);
  CHECK(off.ate.rmse > 3 * joint.ate.rmse);
}
