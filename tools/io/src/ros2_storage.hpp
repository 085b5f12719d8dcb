#pragma once
// One storage file of a ROS 2 bag: the interface the MCAP and sqlite3 readers implement.
#include <memory>
#include <string>
#include <vector>

#include "stlio/io/ros2_bag.hpp"

namespace stlio::io {

struct Ros2BagReader::Storage {
  virtual ~Storage() = default;
  virtual std::vector<Ros2Topic> topics() const = 0;
  virtual void read(const std::vector<std::string>& topics,
                    const std::function<void(const Ros2Message&)>& fn) const = 0;
};

std::unique_ptr<Ros2BagReader::Storage> openMcap(const std::string& path);
std::unique_ptr<Ros2BagReader::Storage> openDb3(const std::string& path);

}  // namespace stlio::io
