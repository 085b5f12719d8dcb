#pragma once
// The point-cloud topic in whichever of its DDS types it carries: sensor_msgs/PointCloud2, or
// the Livox CustomMsg as livox_ros_driver2 (Mid-360, HAP) or livox_interfaces (Avia, Horizon,
// Mid-40; livox_ros2_driver) names it.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/stlio_messages.hpp"

namespace stlio::dds {

enum class PointsType { kPointCloud2, kLivoxDriver2, kLivoxInterfaces };
// "pointcloud2", "livox_ros_driver2", "livox_interfaces"; throws std::invalid_argument.
PointsType parsePointsType(const std::string& text);
const char* toString(PointsType type);

class PointsReader {
 public:
  using CloudCallback = std::function<void(io::PointCloud2Message&&)>;
  using LivoxCallback = std::function<void(io::LivoxCustomMessage&&)>;
  // With callbacks (the one of the type is used) samples arrive on Cyclone's thread; without,
  // take them with takeClouds() / takeLivox().
  PointsReader(const Participant& participant, const std::string& topic, const TopicQos& qos,
               PointsType type, CloudCallback on_cloud = {}, LivoxCallback on_livox = {});
  ~PointsReader();
  std::vector<io::PointCloud2Message> takeClouds();
  std::vector<io::LivoxCustomMessage> takeLivox();
  uint32_t matchedWriters() const;

 private:
  std::unique_ptr<Reader<io::PointCloud2Message>> cloud_;
  std::unique_ptr<Reader<LivoxDriver2Message>> driver2_;
  std::unique_ptr<Reader<LivoxInterfacesMessage>> interfaces_;
};

class PointsWriter {
 public:
  PointsWriter(const Participant& participant, const std::string& topic, const TopicQos& qos,
               PointsType type);
  ~PointsWriter();
  void write(const io::PointCloud2Message& cloud);  // needs PointsType::kPointCloud2
  void write(const io::LivoxCustomMessage& cloud);  // needs one of the Livox types
  uint32_t matchedReaders() const;

 private:
  PointsType type_;
  std::unique_ptr<Writer<io::PointCloud2Message>> cloud_;
  std::unique_ptr<Writer<LivoxDriver2Message>> driver2_;
  std::unique_ptr<Writer<LivoxInterfacesMessage>> interfaces_;
};

}  // namespace stlio::dds
