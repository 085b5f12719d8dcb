// sensor_msgs/PointCloud2 as a DDS peer sends it (CDR) into the daemon's decoding: Cyclone's
// validation, then the field-list driven decoder with each time convention. Anything but the
// documented errors (DdsError, DecodeError), or a crash, is a finding.
#include <cstddef>
#include <cstdint>

#include "stlio/dds/cdr.hpp"
#include "stlio/dds/dds_error.hpp"
#include "stlio/io/point_cloud_decode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stlio;
  if (size < 1) return 0;
  io::PointCloud2Message cloud;
  try {
    cloud = dds::decodeCdr<io::PointCloud2Message>(data + 1, size - 1);
  } catch (const dds::DdsError&) {
    return 0;
  }
  io::CloudDecodeOptions options;  // the first byte picks the decoder's options
  options.time = static_cast<io::TimeConvention>(data[0] % 7);
  options.stamp = data[0] & 0x10 ? io::StampPosition::kSweepEnd : io::StampPosition::kSweepStart;
  options.allow_azimuth_time = data[0] & 0x20;
  options.clockwise = data[0] & 0x40;
  try {
    io::DecodeStats stats;
    const Scan scan = io::decodePointCloud2(cloud, options, &stats);
    (void)scan;
  } catch (const io::DecodeError&) {
  }
  return 0;
}
