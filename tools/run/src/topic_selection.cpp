#include "stlio/run/topic_selection.hpp"

#include <algorithm>

#include <functional>

namespace stlio::run {
namespace {

std::string describe(const io::BagTopic& t) {
  return t.name + " (" + t.datatype + ", " + std::to_string(t.message_count) + " messages)";
}

std::string listAll(const std::vector<io::BagTopic>& topics) {
  std::string out;
  for (const auto& t : topics) out += (out.empty() ? "" : ", ") + describe(t);
  return out.empty() ? "none" : out;
}

// `what` names the kind ("IMU", "point-cloud"), `option` how to choose (for the messages).
const io::BagTopic& pick(const std::vector<io::BagTopic>& topics, const std::string& requested,
                         const std::function<bool(const std::string&)>& accepts,
                         const std::string& what, const std::string& types,
                         const std::string& option) {
  if (!requested.empty()) {
    for (const auto& t : topics) {
      if (t.name != requested) continue;
      if (!accepts(t.datatype))
        throw TopicError(what + " topic '" + requested + "' carries " + t.datatype + ", expected " +
                         types);
      return t;
    }
    throw TopicError("the bag has no topic '" + requested + "' (requested as " + what +
                     " topic; topics: " + listAll(topics) + ")");
  }
  std::vector<const io::BagTopic*> candidates;
  for (const auto& t : topics) {
    if (accepts(t.datatype)) candidates.push_back(&t);
  }
  if (candidates.empty())
    throw TopicError("no " + what + " topic (" + types +
                     ") in the bag (topics: " + listAll(topics) + ")");
  if (candidates.size() > 1) {
    std::string names;
    for (const auto* t : candidates) names += (names.empty() ? "" : ", ") + describe(*t);
    throw TopicError("several " + what + " topics: " + names + "; choose one with " + option);
  }
  return *candidates.front();
}

}  // namespace

bool isImuType(const std::string& datatype) { return datatype == "sensor_msgs/Imu"; }

bool isCloudType(const std::string& datatype) {
  return datatype == "sensor_msgs/PointCloud2" || datatype == "livox_ros_driver/CustomMsg" ||
         datatype == "livox_ros_driver2/CustomMsg";
}

SelectedTopics selectTopics(const std::vector<io::BagTopic>& topics, const std::string& imu_topic,
                            const std::string& points_topic, bool imu_required) {
  SelectedTopics s;
  const bool any_imu = std::any_of(topics.begin(), topics.end(),
                                   [](const io::BagTopic& t) { return isImuType(t.datatype); });
  if (imu_required || !imu_topic.empty() || any_imu) {
    const io::BagTopic& imu = pick(topics, imu_topic, isImuType, "IMU", "sensor_msgs/Imu",
                                   "--imu-topic or input.imu_topic");
    s.imu = imu.name;
    s.imu_messages = imu.message_count;
  }
  const io::BagTopic& points = pick(topics, points_topic, isCloudType, "point-cloud",
                                    "sensor_msgs/PointCloud2 or livox_ros_driver(2)/CustomMsg",
                                    "--points-topic or input.points_topic");
  s.points = points.name;
  s.points_datatype = points.datatype;
  s.points_kind = points.datatype == "sensor_msgs/PointCloud2" ? CloudKind::kPointCloud2
                                                               : CloudKind::kLivoxCustom;
  s.points_messages = points.message_count;
  return s;
}

}  // namespace stlio::run
