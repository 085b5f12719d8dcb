// livox_ros_driver2/CustomMsg as a DDS peer sends it (CDR) into the daemon's decoding.
#include <cstddef>
#include <cstdint>

#include "stlio/dds/cdr.hpp"
#include "stlio/dds/dds_error.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/point_cloud_decode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stlio;
  dds::LivoxDriver2Message msg;
  try {
    msg = dds::decodeCdr<dds::LivoxDriver2Message>(data, size);
  } catch (const dds::DdsError&) {
    return 0;
  }
  try {
    const Scan scan = io::decodeLivoxCustom(msg);
    (void)scan;
  } catch (const io::DecodeError&) {
  }
  return 0;
}
