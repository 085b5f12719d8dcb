#include "recording.hpp"

#include "stlio/dds/cdr.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/ros2_bag.hpp"

namespace stlio::replay {
namespace {

class Ros1Recording : public Recording {
 public:
  explicit Ros1Recording(const std::string& path) : bag_(path) {}
  std::vector<io::BagTopic> topics() const override { return bag_.topics(); }
  void readImu(const std::string& topic, const ImuFn& fn) const override {
    io::BagHandlers h;
    h.imu = [&](const std::string&, int64_t t, const io::ImuMessage& m) { fn(t, m); };
    bag_.read({topic}, h);
  }
  void readClouds(const std::string& topic, const CloudFn& on_cloud,
                  const LivoxFn& on_livox) const override {
    io::BagHandlers h;
    h.cloud = [&](const std::string&, int64_t t, const io::PointCloud2Message& m) {
      on_cloud(t, m);
    };
    h.livox = [&](const std::string&, int64_t t, const io::LivoxCustomMessage& m) {
      on_livox(t, m);
    };
    bag_.read({topic}, h);
  }
  const char* kind() const override { return "ROS 1 bag"; }

 private:
  io::BagReader bag_;
};

// ROS 2 type names in the ROS 1 spelling the topic selection knows.
std::string ros1Spelling(const std::string& ros2_type) {
  if (ros2_type == "livox_interfaces/msg/CustomMsg") return "livox_ros_driver/CustomMsg";
  const size_t msg = ros2_type.find("/msg/");
  return msg == std::string::npos ? ros2_type
                                  : ros2_type.substr(0, msg) + "/" + ros2_type.substr(msg + 5);
}

class Ros2Recording : public Recording {
 public:
  explicit Ros2Recording(const std::string& path) : bag_(path) {}
  std::vector<io::BagTopic> topics() const override {
    std::vector<io::BagTopic> out;
    for (const io::Ros2Topic& t : bag_.topics()) {
      if (t.serialization_format != "cdr") continue;  // nothing else can be decoded
      out.push_back({t.name, ros1Spelling(t.type), t.message_count});
    }
    return out;
  }
  void readImu(const std::string& topic, const ImuFn& fn) const override {
    bag_.read({topic}, [&](const io::Ros2Message& m) {
      fn(m.log_time_ns, dds::decodeCdr<io::ImuMessage>(m.data, m.size));
    });
  }
  void readClouds(const std::string& topic, const CloudFn& on_cloud,
                  const LivoxFn& on_livox) const override {
    bag_.read({topic}, [&](const io::Ros2Message& m) {
      if (m.type == "sensor_msgs/msg/PointCloud2")
        on_cloud(m.log_time_ns, dds::decodeCdr<io::PointCloud2Message>(m.data, m.size));
      else if (m.type == "livox_ros_driver2/msg/CustomMsg")
        on_livox(m.log_time_ns, dds::decodeCdr<dds::LivoxDriver2Message>(m.data, m.size));
      else if (m.type == "livox_interfaces/msg/CustomMsg")
        on_livox(m.log_time_ns, dds::decodeCdr<dds::LivoxInterfacesMessage>(m.data, m.size));
      else
        throw std::runtime_error(m.topic + " has type " + m.type + ": not a point cloud");
    });
  }
  const char* kind() const override { return "ROS 2 bag"; }

 private:
  io::Ros2BagReader bag_;
};

}  // namespace

std::unique_ptr<Recording> Recording::open(const std::string& path) {
  if (io::isRos2Bag(path)) return std::make_unique<Ros2Recording>(path);
  return std::make_unique<Ros1Recording>(path);
}

}  // namespace stlio::replay
