#pragma once
// A simulated sweep as the driver publishes it, and its ground-truth label cloud.
#include <cstdint>
#include <optional>

#include "stlio/core/point_label.hpp"
#include "stlio/io/messages.hpp"
#include "stlio/sim/sensor_model.hpp"
#include "stlio/sim/sweep.hpp"

namespace stlio::sim {

struct SweepMessages {
  std::optional<io::PointCloud2Message> cloud;  // PointCloud2 formats
  std::optional<io::LivoxCustomMessage> livox;  // CustomMsg formats
  // One point per point of the published message, same order: x y z (float32, LiDAR frame, NaN
  // for non-returns), label (uint8), object_id (uint16, 0 = static or none).
  io::PointCloud2Message labels;
  // Indices into SimulatedSweep::rays of the published points, in message order.
  std::vector<uint32_t> published;
};

SweepMessages formatSweep(const SensorSpec& sensor, const SimulatedSweep& sweep,
                          int64_t sweep_start_ns);

}  // namespace stlio::sim
