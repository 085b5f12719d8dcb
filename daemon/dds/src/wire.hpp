#pragma once
// How each plain message maps to its generated C type (idl/). Writing builds a C sample that
// points into the message's own buffers (nothing copied), valid for the one dds_write call.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <string>

#include "livox_interfaces.h"
#include "livox_ros_driver2.h"
#include "nav_msgs.h"
#include "sensor_msgs.h"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/messages.hpp"
#include "stlio_msgs.h"

namespace stlio::dds {

template <class Message>
struct Wire;

// Called with a C sample built over a message's buffers (dds_write, or CDR encoding).
using SampleUse = std::function<dds_return_t(const void* sample)>;

#define STLIO_WIRE(Message, CType)                                                \
  template <>                                                                     \
  struct Wire<Message> {                                                          \
    using Sample = CType;                                                         \
    static const dds_topic_descriptor_t* descriptor();                            \
    static Message fromDds(const Sample& sample);                                 \
    static dds_return_t withSample(const Message& message, const SampleUse& use); \
  }

STLIO_WIRE(io::ImuMessage, sensor_msgs_msg_dds__Imu_);
STLIO_WIRE(io::PointCloud2Message, sensor_msgs_msg_dds__PointCloud2_);
STLIO_WIRE(io::OdometryMessage, nav_msgs_msg_dds__Odometry_);
STLIO_WIRE(LivoxDriver2Message, livox_ros_driver2_msg_dds__CustomMsg_);
STLIO_WIRE(LivoxInterfacesMessage, livox_interfaces_msg_dds__CustomMsg_);
STLIO_WIRE(ScanLabelsMessage, stlio_msgs_msg_dds__ScanLabels_);
STLIO_WIRE(MapDeltaMessage, stlio_msgs_msg_dds__MapDelta_);
STLIO_WIRE(MapSnapshotMessage, stlio_msgs_msg_dds__MapSnapshot_);
STLIO_WIRE(StatusMessage, stlio_msgs_msg_dds__Status_);
#undef STLIO_WIRE

// Shared by both wire files.
io::Header headerFromDds(const std_msgs_msg_dds__Header_& header);
std_msgs_msg_dds__Header_ headerToDds(const io::Header& header);  // points into `header`
// A C sequence over a C++ buffer it does not own (never freed by Cyclone: _release false).
template <class Seq, class T>
inline Seq borrowed(const T* data, size_t size) {
  Seq s{};
  s._maximum = s._length = static_cast<uint32_t>(size);
  s._buffer = const_cast<T*>(data);
  s._release = false;
  return s;
}
inline char* cString(const std::string& text) { return const_cast<char*>(text.c_str()); }
inline std::string fromCString(const char* text) {
  return text ? std::string(text) : std::string();
}

}  // namespace stlio::dds
