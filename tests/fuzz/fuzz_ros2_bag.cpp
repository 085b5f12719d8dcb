// A ROS 2 bag file (MCAP; FUZZ_DB3 builds the sqlite3 .db3 variant) into stlio-replay's reader:
// topics, then every message. Ros2BagError is the only expected failure.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "stlio/io/ros2_bag.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
#ifdef FUZZ_DB3
  static stlio::fuzz::InputFile file(".db3");
#else
  static stlio::fuzz::InputFile file(".mcap");
#endif
  try {
    const stlio::io::Ros2BagReader reader(file.write(data, size));
    size_t bytes = 0;
    for (const stlio::io::Ros2Topic& t : reader.topics()) bytes += t.name.size();
    reader.read({}, [&](const stlio::io::Ros2Message& m) { bytes += m.size; });
    (void)bytes;
  } catch (const stlio::io::Ros2BagError&) {
  }
  return 0;
}
