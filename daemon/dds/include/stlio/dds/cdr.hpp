#pragma once
// ROS 2 / DDS CDR payloads (4-byte encapsulation header + XCDR1 data, as ROS 2 bags store them)
// to the plain message structs, by Cyclone's own (de)serialiser: the bytes are validated
// (dds_stream_normalize_data) before they are read, so a malformed payload is an error, never a
// crash. Message: io::ImuMessage, io::PointCloud2Message, io::OdometryMessage,
// LivoxDriver2Message, LivoxInterfacesMessage.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace stlio::dds {

// Throws DdsError naming what is wrong (short, unknown encapsulation, malformed data).
template <class Message>
Message decodeCdr(const uint8_t* data, size_t size);

// The CDR a DDS writer would send (little-endian XCDR1 with its 4-byte header), as ROS 2 bags
// store messages.
template <class Message>
std::vector<uint8_t> encodeCdr(const Message& message);

}  // namespace stlio::dds
