#include "stlio/dds/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "stlio/dds/dds_error.hpp"
#include "wire.hpp"

namespace stlio::dds {

template <class Message>
Message decodeCdr(const uint8_t* data, size_t size) {
  using Sample = typename Wire<Message>::Sample;
  const dds_topic_descriptor_t* desc = Wire<Message>::descriptor();
  if (size <= 4)
    throw DdsError("CDR payload of " + std::to_string(size) + " bytes for " + desc->m_typename +
                   ": no data after the header");
  // Encapsulation: 00 00 CDR big-endian, 00 01 CDR little-endian (XCDR1, what ROS 2 writes).
  if (data[0] != 0 || data[1] > 1)
    throw DdsError(std::string("CDR payload for ") + desc->m_typename +
                   ": unsupported encapsulation " + std::to_string(data[0]) + " " +
                   std::to_string(data[1]) + " (only classic CDR)");
  const bool big_endian = data[1] == 0;
#if DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN
  const bool swap = big_endian;
#else
  const bool swap = !big_endian;
#endif
  std::vector<char> body(data + 4, data + size);  // normalised (validated, swapped) in place
  uint32_t offset = 0;
  if (body.size() > UINT32_MAX ||
      dds_stream_normalize_data(body.data(), &offset, static_cast<uint32_t>(body.size()), swap,
                                CDR_ENC_VERSION_1, desc->m_ops) == nullptr)
    throw DdsError(std::string("malformed CDR payload for ") + desc->m_typename + " (" +
                   std::to_string(size) + " bytes)");
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(body.size()), body.data(), CDR_ENC_VERSION_1);
  Sample sample;
  std::memset(&sample, 0, sizeof sample);
  dds_stream_read(&is, reinterpret_cast<char*>(&sample), desc->m_ops);
  Message out;
  try {
    out = Wire<Message>::fromDds(sample);
  } catch (...) {
    dds_sample_free(&sample, desc, DDS_FREE_CONTENTS);
    throw;
  }
  dds_sample_free(&sample, desc, DDS_FREE_CONTENTS);
  return out;
}

template <class Message>
std::vector<uint8_t> encodeCdr(const Message& message) {
  std::vector<uint8_t> out;
  Wire<Message>::withSample(message, [&](const void* sample) {
    dds_ostream_t os;
    dds_ostream_init(&os, 0, CDR_ENC_VERSION_1);
    dds_stream_write(&os, static_cast<const char*>(sample), Wire<Message>::descriptor()->m_ops);
    out.reserve(4 + os.m_index);
    out = {0, DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN ? uint8_t{1} : uint8_t{0}, 0, 0};
    out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
    dds_ostream_fini(&os);
    return DDS_RETCODE_OK;
  });
  return out;
}

template io::ImuMessage decodeCdr<io::ImuMessage>(const uint8_t*, size_t);
template io::PointCloud2Message decodeCdr<io::PointCloud2Message>(const uint8_t*, size_t);
template io::OdometryMessage decodeCdr<io::OdometryMessage>(const uint8_t*, size_t);
template LivoxDriver2Message decodeCdr<LivoxDriver2Message>(const uint8_t*, size_t);
template LivoxInterfacesMessage decodeCdr<LivoxInterfacesMessage>(const uint8_t*, size_t);
template std::vector<uint8_t> encodeCdr(const io::ImuMessage&);
template std::vector<uint8_t> encodeCdr(const io::PointCloud2Message&);
template std::vector<uint8_t> encodeCdr(const io::OdometryMessage&);
template std::vector<uint8_t> encodeCdr(const LivoxDriver2Message&);
template std::vector<uint8_t> encodeCdr(const LivoxInterfacesMessage&);

}  // namespace stlio::dds
