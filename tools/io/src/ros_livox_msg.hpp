#pragma once
// Internal: livox_ros_driver/CustomMsg and livox_ros_driver2/CustomMsg as ROS 1 message types.
// Livox's message packages are not in Debian, so the type, its traits and its serializer are
// spelled out here, the way gencpp would generate them. Both packages define the same fields and
// hence have the same MD5; only the datatype name and the nested type's name differ.
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <array>
#include <cstdint>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::io::ros_livox {

struct CustomPoint {
  uint32_t offset_time = 0;
  float x = 0.f, y = 0.f, z = 0.f;
  uint8_t reflectivity = 0, tag = 0, line = 0;
};

template <LivoxDriver Driver>
struct CustomMsg {
  std_msgs::Header header;
  uint64_t timebase = 0;
  uint32_t point_num = 0;
  uint8_t lidar_id = 0;
  std::array<uint8_t, 3> rsvd{};
  std::vector<CustomPoint> points;
};

// What genpy computes for the definition below (checked by tests/io against genpy itself).
constexpr const char* kCustomMsgMd5 = "e4d6829bdfe657cb6c21a746c86b21a6";
const char* customMsgDataType(LivoxDriver driver);
const char* customMsgDefinition(LivoxDriver driver);  // full text incl. Header and CustomPoint

}  // namespace stlio::io::ros_livox

namespace ros {
namespace message_traits {

template <stlio::io::LivoxDriver D>
struct IsMessage<stlio::io::ros_livox::CustomMsg<D>> : TrueType {};
template <stlio::io::LivoxDriver D>
struct IsFixedSize<stlio::io::ros_livox::CustomMsg<D>> : FalseType {};
template <stlio::io::LivoxDriver D>
struct HasHeader<stlio::io::ros_livox::CustomMsg<D>> : TrueType {};

template <stlio::io::LivoxDriver D>
struct MD5Sum<stlio::io::ros_livox::CustomMsg<D>> {
  static const char* value() { return stlio::io::ros_livox::kCustomMsgMd5; }
  static const char* value(const stlio::io::ros_livox::CustomMsg<D>&) { return value(); }
};
template <stlio::io::LivoxDriver D>
struct DataType<stlio::io::ros_livox::CustomMsg<D>> {
  static const char* value() { return stlio::io::ros_livox::customMsgDataType(D); }
  static const char* value(const stlio::io::ros_livox::CustomMsg<D>&) { return value(); }
};
template <stlio::io::LivoxDriver D>
struct Definition<stlio::io::ros_livox::CustomMsg<D>> {
  static const char* value() { return stlio::io::ros_livox::customMsgDefinition(D); }
  static const char* value(const stlio::io::ros_livox::CustomMsg<D>&) { return value(); }
};

}  // namespace message_traits

namespace serialization {

template <>
struct Serializer<stlio::io::ros_livox::CustomPoint> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.offset_time);
    stream.next(m.x);
    stream.next(m.y);
    stream.next(m.z);
    stream.next(m.reflectivity);
    stream.next(m.tag);
    stream.next(m.line);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

template <stlio::io::LivoxDriver D>
struct Serializer<stlio::io::ros_livox::CustomMsg<D>> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.timebase);
    stream.next(m.point_num);
    stream.next(m.lidar_id);
    // uint8[3]: a fixed-size array is serialized without a length prefix.
    for (auto& byte : m.rsvd) stream.next(byte);
    stream.next(m.points);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization
}  // namespace ros
