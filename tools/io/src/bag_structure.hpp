#pragma once
// A check of a ROS 1 bag's record framing before librosbag_storage reads it. roscpp's header
// parser (ros::Header::parse) trusts each field's length prefix, so a corrupt bag makes it read
// past its buffer (found by fuzz_ros1_bag under ASan); rosbag itself only checks the record
// lengths it needs. Here every record outside compressed chunks, and inside uncompressed ones,
// must frame exactly: header length, fields of `name=value` within it, data length within the
// file.
#include <string>

namespace stlio::io {

// Throws BagError naming the path, the byte offset and what is wrong. Files that are not
// version 2.0 bags are left to librosbag_storage's own error. Reads record headers and seeks
// past their data (uncompressed chunks are read to check the records inside).
void checkBagFraming(const std::string& path);

}  // namespace stlio::io
