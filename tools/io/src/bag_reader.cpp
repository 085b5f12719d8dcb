// BagReader: ROS 1 bags through Debian's librosbag_storage, messages decoded by datatype.
#include <rosbag/bag.h>
#include <rosbag/query.h>
#include <rosbag/view.h>

#include <map>
#include <optional>
#include <set>
#include <variant>

#include "bag_structure.hpp"
#include "ros_convert.hpp"
#include "stlio/io/bag.hpp"

namespace stlio::io {
namespace {

enum class Kind { kImu, kCloud, kLivoxV1, kLivoxV2, kOdometry, kUnsupported };

Kind kindOf(const std::string& datatype) {
  if (datatype == "sensor_msgs/Imu") return Kind::kImu;
  if (datatype == "sensor_msgs/PointCloud2") return Kind::kCloud;
  if (datatype == "livox_ros_driver/CustomMsg") return Kind::kLivoxV1;
  if (datatype == "livox_ros_driver2/CustomMsg") return Kind::kLivoxV2;
  if (datatype == "nav_msgs/Odometry") return Kind::kOdometry;
  return Kind::kUnsupported;
}

bool hasHandler(Kind kind, const BagHandlers& h) {
  switch (kind) {
    case Kind::kImu:
      return static_cast<bool>(h.imu);
    case Kind::kCloud:
      return static_cast<bool>(h.cloud);
    case Kind::kLivoxV1:
    case Kind::kLivoxV2:
      return static_cast<bool>(h.livox);
    case Kind::kOdometry:
      return static_cast<bool>(h.odometry);
    case Kind::kUnsupported:
      break;
  }
  return false;
}

// Deserializes from the raw bytes instead of MessageInstance::instantiate<T>(), which refuses a
// message whose MD5 differs from the compiled one: the datatype decides, whatever MD5 a recorder
// wrote (livox messages in particular come from out-of-tree packages).
template <class RosMsg>
RosMsg deserialize(const rosbag::MessageInstance& m) {
  std::vector<uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  m.write(out);
  RosMsg msg;
  ros::serialization::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, msg);
  return msg;
}

using Decoded = std::variant<ImuMessage, PointCloud2Message, LivoxCustomMessage, OdometryMessage>;

Decoded decode(Kind kind, const rosbag::MessageInstance& m) {
  switch (kind) {
    case Kind::kImu:
      return ros_convert::fromRos(deserialize<sensor_msgs::Imu>(m));
    case Kind::kCloud:
      return ros_convert::fromRos(deserialize<sensor_msgs::PointCloud2>(m));
    case Kind::kLivoxV1:
      return ros_convert::fromRos(deserialize<ros_livox::CustomMsg<LivoxDriver::kV1>>(m));
    case Kind::kLivoxV2:
      return ros_convert::fromRos(deserialize<ros_livox::CustomMsg<LivoxDriver::kV2>>(m));
    case Kind::kOdometry:
      return ros_convert::fromRos(deserialize<nav_msgs::Odometry>(m));
    case Kind::kUnsupported:
      break;
  }
  throw BagError("internal: unsupported message kind");
}

void dispatch(const std::string& topic, int64_t receive_ns, const Decoded& msg,
              const BagHandlers& h) {
  if (const auto* imu = std::get_if<ImuMessage>(&msg)) h.imu(topic, receive_ns, *imu);
  if (const auto* cloud = std::get_if<PointCloud2Message>(&msg)) h.cloud(topic, receive_ns, *cloud);
  if (const auto* livox = std::get_if<LivoxCustomMessage>(&msg)) h.livox(topic, receive_ns, *livox);
  if (const auto* odom = std::get_if<OdometryMessage>(&msg)) h.odometry(topic, receive_ns, *odom);
}

}  // namespace

struct BagReader::Impl {
  std::string path;
  rosbag::Bag bag;

  std::string topicList() const {
    rosbag::View view(bag);
    std::set<std::string> names;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) names.insert(c->topic);
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    return list.empty() ? "none" : list;
  }

  // Fails before replaying anything, so a caller never sees half a bag.
  void checkSelection(const std::vector<std::string>& topics, rosbag::View& view,
                      const BagHandlers& handlers) const {
    std::set<std::string> present;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      present.insert(c->topic);
      const Kind kind = kindOf(c->datatype);
      if (kind == Kind::kUnsupported) {
        throw BagError("bag '" + path + "': topic '" + c->topic + "' has type " + c->datatype +
                       ", which stlio cannot read (supported: sensor_msgs/Imu, "
                       "sensor_msgs/PointCloud2, livox_ros_driver/CustomMsg, "
                       "livox_ros_driver2/CustomMsg, nav_msgs/Odometry)");
      }
      if (!hasHandler(kind, handlers)) {
        throw BagError("bag '" + path + "': topic '" + c->topic + "' (" + c->datatype +
                       ") was selected but no handler for that type was given");
      }
    }
    for (const std::string& t : topics) {
      if (present.count(t) == 0) {
        throw BagError("bag '" + path + "' has no topic '" + t + "' (topics: " + topicList() + ")");
      }
    }
  }
};

BagReader::BagReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  checkBagFraming(path);  // before roscpp's header parser, which trusts the field lengths
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw BagError("cannot open bag '" + path + "': " + e.what());
  }
}

BagReader::~BagReader() = default;

std::vector<BagTopic> BagReader::topics() const {
  try {
    rosbag::View view(impl_->bag);
    std::map<std::string, BagTopic> by_name;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      BagTopic& topic = by_name[c->topic];
      if (topic.name.empty()) {
        topic.name = c->topic;
        topic.datatype = c->datatype;
        rosbag::View count(impl_->bag, rosbag::TopicQuery(c->topic));
        topic.message_count = count.size();
      }
    }
    std::vector<BagTopic> out;
    for (auto& entry : by_name) out.push_back(entry.second);
    return out;
  } catch (const std::exception& e) {
    throw BagError("bag '" + impl_->path + "': " + e.what());
  }
}

void BagReader::read(const std::vector<std::string>& topics, const BagHandlers& handlers) const {
  std::optional<rosbag::View> view;
  try {
    if (topics.empty()) {
      view.emplace(impl_->bag);
    } else {
      view.emplace(impl_->bag, rosbag::TopicQuery(topics));
    }
  } catch (const std::exception& e) {
    throw BagError("bag '" + impl_->path + "': " + e.what());
  }
  impl_->checkSelection(topics, *view, handlers);

  // Bag errors are wrapped; exceptions thrown by the handlers pass through unchanged.
  auto it = view->begin();
  while (true) {
    std::string topic;
    int64_t receive_ns = 0;
    std::optional<Decoded> msg;
    try {
      if (it == view->end()) break;
      topic = it->getTopic();
      receive_ns = static_cast<int64_t>(it->getTime().toNSec());
      msg = decode(kindOf(it->getDataType()), *it);
    } catch (const std::exception& e) {
      throw BagError("bag '" + impl_->path + "': cannot read a message on '" + topic + "' at " +
                     std::to_string(receive_ns) + " ns: " + e.what());
    }
    dispatch(topic, receive_ns, *msg, handlers);
    try {
      ++it;
    } catch (const std::exception& e) {
      throw BagError("bag '" + impl_->path + "': " + e.what());
    }
  }
}

}  // namespace stlio::io
