// BagWriter: ROS 1 bags through Debian's librosbag_storage.
#include <rosbag/bag.h>

#include <map>

#include "ros_convert.hpp"
#include "stlio/io/bag.hpp"

namespace stlio::io {

struct BagWriter::Impl {
  std::string path;
  rosbag::Bag bag;
  bool open = false;
  std::map<std::string, uint32_t> seq;            // ROS 1 header seq: a counter per topic
  std::map<std::string, std::string> topic_type;  // rosbag would silently reuse a topic's
                                                  // connection for a different type

  // Checks the topic/type pairing and returns the topic's next header seq.
  uint32_t prepare(const std::string& topic, const std::string& datatype) {
    if (!open) throw BagError("bag '" + path + "' is closed; cannot write '" + topic + "'");
    auto [it, inserted] = topic_type.emplace(topic, datatype);
    if (!inserted && it->second != datatype) {
      throw BagError("bag '" + path + "': topic '" + topic + "' already carries " + it->second +
                     ", cannot also write " + datatype);
    }
    return seq[topic]++;
  }

  template <class RosMsg>
  void write(const std::string& topic, int64_t receive_ns, const RosMsg& msg) {
    const ros::Time time = ros_convert::toRosTime(receive_ns, "receive time on '" + topic + "'");
    try {
      bag.write(topic, time, msg);
    } catch (const std::exception& e) {
      throw BagError("bag '" + path + "': cannot write '" + topic + "': " + e.what());
    }
  }
};

BagWriter::BagWriter(const std::string& path, BagCompression compression)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
    switch (compression) {
      case BagCompression::kNone:
        impl_->bag.setCompression(rosbag::compression::Uncompressed);
        break;
      case BagCompression::kBz2:
        impl_->bag.setCompression(rosbag::compression::BZ2);
        break;
      case BagCompression::kLz4:
        impl_->bag.setCompression(rosbag::compression::LZ4);
        break;
    }
  } catch (const std::exception& e) {
    throw BagError("cannot create bag '" + path + "': " + e.what());
  }
  impl_->open = true;
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; call close() explicitly to see errors.
  }
}

void BagWriter::write(const std::string& topic, int64_t receive_ns, const ImuMessage& msg) {
  const uint32_t seq = impl_->prepare(topic, "sensor_msgs/Imu");
  impl_->write(topic, receive_ns, ros_convert::toRos(msg, seq));
}

void BagWriter::write(const std::string& topic, int64_t receive_ns, const PointCloud2Message& msg) {
  const uint32_t seq = impl_->prepare(topic, "sensor_msgs/PointCloud2");
  impl_->write(topic, receive_ns, ros_convert::toRos(msg, seq));
}

void BagWriter::write(const std::string& topic, int64_t receive_ns, const LivoxCustomMessage& msg,
                      LivoxDriver driver) {
  const uint32_t seq = impl_->prepare(topic, ros_livox::customMsgDataType(driver));
  if (driver == LivoxDriver::kV1) {
    impl_->write(topic, receive_ns, ros_convert::toRos<LivoxDriver::kV1>(msg, seq));
  } else {
    impl_->write(topic, receive_ns, ros_convert::toRos<LivoxDriver::kV2>(msg, seq));
  }
}

void BagWriter::write(const std::string& topic, int64_t receive_ns, const OdometryMessage& msg) {
  const uint32_t seq = impl_->prepare(topic, "nav_msgs/Odometry");
  impl_->write(topic, receive_ns, ros_convert::toRos(msg, seq));
}

void BagWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    throw BagError("cannot close bag '" + impl_->path + "': " + e.what());
  }
}

}  // namespace stlio::io
