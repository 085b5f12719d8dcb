// A ROS 1 bag file into the readers of stlio-run and stlio-replay: topics, then every message of
// the supported types. BagError is the only expected failure.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "stlio/io/bag.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stlio::io;
  static stlio::fuzz::InputFile file(".bag");
  try {
    const BagReader reader(file.write(data, size));
    (void)reader.topics();
    size_t seen = 0;
    BagHandlers h;
    h.imu = [&](const std::string&, int64_t, const ImuMessage&) { ++seen; };
    h.cloud = [&](const std::string&, int64_t, const PointCloud2Message& m) { seen += m.width; };
    h.livox = [&](const std::string&, int64_t, const LivoxCustomMessage&) { ++seen; };
    h.odometry = [&](const std::string&, int64_t, const OdometryMessage&) { ++seen; };
    reader.read({}, h);
    (void)seen;
  } catch (const BagError&) {
  }
  return 0;
}
