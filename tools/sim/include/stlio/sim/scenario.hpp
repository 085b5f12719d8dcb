#pragma once
// A complete simulated sequence: world, sensor, IMU, trajectory, and the run's parameters.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stlio/sim/imu_model.hpp"
#include "stlio/sim/moving_object.hpp"
#include "stlio/sim/sensor_model.hpp"
#include "stlio/sim/trajectory.hpp"
#include "stlio/sim/world.hpp"

namespace stlio::sim {

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  uint64_t seed = 1;
  double duration = 60.0;                    // s
  int64_t start_ns = 1700000000000000000LL;  // absolute time of the first sample
  SensorSpec sensor;
  ImuSpec imu;
  TrajectorySpec trajectory;
  std::optional<GroundPlane> ground = GroundPlane{};
  std::vector<StaticPrimitive> statics;
  std::vector<MovingObject> objects;
};

// Parses a scenario YAML (format documented in config/scenarios/README.md). Unknown keys and bad
// values are errors naming the key path. `sensor_override` (a model name) replaces the
// scenario's sensor model; then only its extrinsic, range_noise and dropout carry over.
Scenario parseScenario(const std::string& yaml_text, const std::string& origin,
                       const std::string& sensor_override = "");
Scenario loadScenario(const std::string& path, const std::string& sensor_override = "");

// The built-in default scene (a short street walk), embedded in the binary.
const char* builtinScenarioYaml();

}  // namespace stlio::sim
