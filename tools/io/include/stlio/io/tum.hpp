#pragma once
// TUM trajectory files: one `t x y z qx qy qz qw` line per pose.
#include <Eigen/Core>
#include <Eigen/Geometry>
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

}  // namespace stlio::io
