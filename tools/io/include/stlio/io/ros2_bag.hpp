#pragma once
// ROS 2 bags (rosbag2): MCAP files (chunks uncompressed, zstd or lz4) and sqlite3 .db3 files, or
// a rosbag2 folder holding them. Messages come as their stored CDR payloads, for the DDS edge to
// forward or decode (stlio/dds/cdr.hpp); no ROS 2 is needed.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace stlio::io {

class Ros2BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Ros2Topic {
  std::string name;
  std::string type;                  // e.g. sensor_msgs/msg/PointCloud2
  std::string serialization_format;  // cdr
  uint64_t message_count = 0;
};

struct Ros2Message {
  const std::string& topic;
  const std::string& type;
  int64_t log_time_ns;  // receive time
  const uint8_t* data;  // CDR: 4-byte encapsulation header, then the payload
  size_t size;
};

// True for a path a Ros2BagReader opens: *.mcap, *.db3, or a folder with metadata.yaml.
bool isRos2Bag(const std::string& path);

class Ros2BagReader {
 public:
  // Throws Ros2BagError naming the file and what is wrong with it.
  explicit Ros2BagReader(const std::string& path);
  ~Ros2BagReader();
  Ros2BagReader(const Ros2BagReader&) = delete;
  Ros2BagReader& operator=(const Ros2BagReader&) = delete;

  std::vector<Ros2Topic> topics() const;
  // The messages of the given topics (all when empty) as stored: MCAP in file order (rosbag2
  // writes them as received), .db3 by timestamp; the files of a split bag in natural name order
  // (_2 before _10). fn is called with a view valid for the call only.
  void read(const std::vector<std::string>& topics,
            const std::function<void(const Ros2Message&)>& fn) const;

  struct Storage;  // one .mcap or .db3 file

 private:
  std::vector<std::unique_ptr<Storage>> files_;
};

// A ROS 2 bag as one MCAP file (profile ros2, message encoding cdr, schemas ros2msg): Header,
// Schema and Channel records, then the messages as they come (unchunked), DataEnd and Footer.
// Readers that scan (rosbag2's MCAP plugin, @mcap/core's stream reader) take it as it is.
class McapWriter {
 public:
  explicit McapWriter(const std::string& path);  // throws Ros2BagError
  ~McapWriter();                                  // close()
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // `definition`: the ROS 2 message definition text (rosbag2's concatenated .msg form).
  uint16_t addChannel(const std::string& topic, const std::string& type,
                      const std::string& definition);
  void write(uint16_t channel, int64_t log_time_ns, const std::vector<uint8_t>& cdr);
  void close();  // throws Ros2BagError when the file could not be written completely

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio::io
