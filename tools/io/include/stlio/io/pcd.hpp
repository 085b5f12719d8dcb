#pragma once
// PCD v0.7 files as used by the static-map benchmark: frames and maps with x y z intensity
// (float32) and the sensor pose in the VIEWPOINT header line (tx ty tz qw qx qy qz).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace stlio::io {

struct PcdPoint {
  float x = 0.f;
  float y = 0.f;
  float z = 0.f;
  float intensity = 0.f;
};

struct PcdCloud {
  std::vector<PcdPoint> points;  // row-major for organised files; NaN points kept as stored
  uint32_t width = 0;
  uint32_t height = 0;
  bool has_intensity = false;  // false: the file has no intensity field and intensities are 0
  Eigen::Vector3d viewpoint_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond viewpoint_orientation = Eigen::Quaterniond::Identity();
  bool has_viewpoint = false;  // the header had a VIEWPOINT line (else the identity above)
};

// Binary PCD with fields x y z intensity (float32, little-endian), height 1. The VIEWPOINT is
// written with round-trip precision (PCL's own writer prints 6 significant digits of a float).
// Throws std::runtime_error naming the file.
void writePcd(const std::string& path, const std::vector<PcdPoint>& points,
              const Eigen::Vector3d& viewpoint_position = Eigen::Vector3d::Zero(),
              const Eigen::Quaterniond& viewpoint_orientation = Eigen::Quaterniond::Identity());

// Reads ascii, binary and binary_compressed PCD files (via PCL) with any field order and numeric
// types; x y z required, intensity optional. The VIEWPOINT is parsed from the header in double
// precision. Throws std::runtime_error naming the file.
PcdCloud readPcd(const std::string& path);

}  // namespace stlio::io
