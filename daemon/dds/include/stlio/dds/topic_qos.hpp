#pragma once
// The QoS of one topic endpoint, in the terms ROS 2 users know (rclcpp's profiles).
#include <cstdint>
#include <string>

namespace stlio::dds {

struct TopicQos {
  bool reliable = true;           // false: BEST_EFFORT
  bool transient_local = false;   // late joiners get the last `depth` samples
  bool keep_all = false;          // KEEP_ALL history instead of KEEP_LAST depth
  int32_t depth = 10;             // KEEP_LAST depth
  int64_t max_blocking_ms = 100;  // a RELIABLE write waits at most this for history room
};

// rclcpp's SensorDataQoS: KEEP_LAST 5, BEST_EFFORT, VOLATILE (what LiDAR / IMU drivers use).
TopicQos sensorDataQos();
// rclcpp's default: KEEP_LAST 10, RELIABLE, VOLATILE.
TopicQos reliableQos(int32_t depth = 10);
// KEEP_LAST depth, RELIABLE, TRANSIENT_LOCAL: the latest samples wait for late joiners.
TopicQos latchedQos(int32_t depth = 1);

// "best_effort" / "reliable"; throws std::invalid_argument otherwise.
bool parseReliability(const std::string& text);

}  // namespace stlio::dds
