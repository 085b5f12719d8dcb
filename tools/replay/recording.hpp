#pragma once
// What stlio-replay reads: a ROS 1 bag (librosbag-storage) or a ROS 2 bag (MCAP, .db3 or a
// rosbag2 folder; CDR decoded by Cyclone's deserialiser), as plain messages with their receive
// times. Topic types are given in the ROS 1 spelling (sensor_msgs/Imu, livox_ros_driver/
// CustomMsg...) so that one topic selection serves both: ROS 2's livox_interfaces/msg/CustomMsg
// reads as livox_ros_driver/CustomMsg (the same sensors, the same layout).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stlio/io/bag.hpp"
#include "stlio/io/messages.hpp"

namespace stlio::replay {

class Recording {
 public:
  using ImuFn = std::function<void(int64_t receive_ns, const io::ImuMessage&)>;
  using CloudFn = std::function<void(int64_t receive_ns, const io::PointCloud2Message&)>;
  using LivoxFn = std::function<void(int64_t receive_ns, const io::LivoxCustomMessage&)>;

  // Throws std::runtime_error naming the file and the problem.
  static std::unique_ptr<Recording> open(const std::string& path);
  virtual ~Recording() = default;
  virtual std::vector<io::BagTopic> topics() const = 0;
  virtual void readImu(const std::string& topic, const ImuFn& fn) const = 0;
  virtual void readClouds(const std::string& topic, const CloudFn& on_cloud,
                          const LivoxFn& on_livox) const = 0;
  virtual const char* kind() const = 0;  // "ROS 1 bag" / "ROS 2 bag"
};

}  // namespace stlio::replay
