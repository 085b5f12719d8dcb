#pragma once
// ROS 1 bag reading and writing (librosbag-storage), behind plain structs. No ROS header leaks
// out of this file: the implementation hides them (pimpl).
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::io {

class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BagTopic {
  std::string name;
  std::string datatype;  // e.g. sensor_msgs/PointCloud2
  uint64_t message_count = 0;
};

struct BagHandlers {
  std::function<void(const std::string& topic, int64_t receive_ns, const ImuMessage&)> imu;
  std::function<void(const std::string& topic, int64_t receive_ns, const PointCloud2Message&)>
      cloud;
  std::function<void(const std::string& topic, int64_t receive_ns, const LivoxCustomMessage&)>
      livox;
  std::function<void(const std::string& topic, int64_t receive_ns, const OdometryMessage&)>
      odometry;
};

class BagReader {
 public:
  explicit BagReader(const std::string& path);  // throws BagError naming the path and cause
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  std::vector<BagTopic> topics() const;
  // Replays the given topics (all when empty) in bag time order, calling the handler for the
  // message's type; a topic with a handler-less or unsupported type is an error.
  void read(const std::vector<std::string>& topics, const BagHandlers& handlers) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class BagCompression { kNone, kBz2, kLz4 };

class BagWriter {
 public:
  BagWriter(const std::string& path, BagCompression compression = BagCompression::kNone);
  ~BagWriter();  // closes the bag
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  void write(const std::string& topic, int64_t receive_ns, const ImuMessage& msg);
  void write(const std::string& topic, int64_t receive_ns, const PointCloud2Message& msg);
  void write(const std::string& topic, int64_t receive_ns, const LivoxCustomMessage& msg,
             LivoxDriver driver = LivoxDriver::kV1);
  void write(const std::string& topic, int64_t receive_ns, const OdometryMessage& msg);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio::io
