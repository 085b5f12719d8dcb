#pragma once
// One LiDAR sweep cast through the world: every ray at its own time, from the sensor pose at
// that time, against the objects where they are at that time.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "stlio/sim/sensor_model.hpp"

namespace stlio::sim {

class Trajectory;
class World;

struct RayReturn {
  Firing firing;
  bool returned = false;
  Eigen::Vector3f point = Eigen::Vector3f::Zero();        // measured, LiDAR frame (noise included)
  Eigen::Vector3d world_point = Eigen::Vector3d::Zero();  // the measured point in the world
  float intensity = 0;
  uint8_t reflectivity = 0;
  uint16_t object_id = 0;  // 0: static structure
};

struct SimulatedSweep {
  uint64_t index = 0;
  double start_time = 0;        // s since sequence start
  double end_time = 0;          // time of the last firing
  std::vector<RayReturn> rays;  // driver order
};

SimulatedSweep simulateSweep(const World& world, const Trajectory& trajectory,
                             const SensorSpec& sensor, uint64_t seed, uint64_t sweep_index);

}  // namespace stlio::sim
