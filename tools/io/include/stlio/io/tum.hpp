#pragma once
// TUM trajectory files: one `t x y z qx qy qz qw` line per pose.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace stlio::io {

struct StampedPose {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// Throws std::runtime_error naming the file and line for malformed input. Comment lines (#) and
// blank lines are skipped.
std::vector<StampedPose> readTum(const std::string& path);
// Writes with enough digits to round-trip doubles (time in s with ns resolution).
void writeTum(const std::string& path, const std::vector<StampedPose>& poses);

// The same file written pose by pose, as they come: a long run's trajectory is not held in
// memory. Each method throws std::runtime_error naming the file.
class TumWriter {
 public:
  explicit TumWriter(const std::string& path);  // created, or emptied
  void append(const StampedPose& pose);
  void flush();  // what is appended is in the file (a process killed later leaves it)
  void close();  // flushed and closed; append() after it throws

 private:
  std::string path_;
  std::ofstream out_;
  std::string line_;  // reused
};

}  // namespace stlio::io
