#pragma once
// Plain-struct mirrors of the recorded messages stlio reads and writes. They carry no ROS or DDS
// types so that bag, MCAP and DDS edges can all produce them and the decoders serve every edge.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace stlio::io {

struct Header {
  int64_t stamp_ns = 0;  // ROS time as nanoseconds since the epoch
  std::string frame_id;
};

struct ImuMessage {
  Header header;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::array<double, 9> orientation_covariance{};
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // rad/s
  std::array<double, 9> angular_velocity_covariance{};
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // raw unit (m/s^2 or g)
  std::array<double, 9> linear_acceleration_covariance{};
};

// sensor_msgs/PointField datatype codes.
enum class PointFieldType : uint8_t {
  kInt8 = 1, kUInt8 = 2, kInt16 = 3, kUInt16 = 4, kInt32 = 5, kUInt32 = 6, kFloat32 = 7,
  kFloat64 = 8,
};
size_t pointFieldTypeSize(uint8_t datatype);  // 0 for an unknown code

struct PointField {
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;  // PointFieldType code, kept raw so that bad input can be reported
  uint32_t count = 1;
};

struct PointCloud2Message {
  Header header;
  uint32_t height = 1;
  uint32_t width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0;
  uint32_t row_step = 0;
  std::vector<uint8_t> data;
  bool is_dense = false;
};

// livox_ros_driver/CustomMsg and livox_ros_driver2/CustomMsg (same layout).
struct LivoxPoint {
  uint32_t offset_time = 0;  // ns since timebase
  float x = 0.f, y = 0.f, z = 0.f;
  uint8_t reflectivity = 0;
  uint8_t tag = 0;
  uint8_t line = 0;
};
enum class LivoxDriver { kV1, kV2 };  // livox_ros_driver vs livox_ros_driver2 package name
struct LivoxCustomMessage {
  Header header;
  uint64_t timebase = 0;  // ns, time of the first point
  uint32_t point_num = 0;
  uint8_t lidar_id = 0;
  std::array<uint8_t, 3> rsvd{};
  std::vector<LivoxPoint> points;
};

struct OdometryMessage {
  Header header;
  std::string child_frame_id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::array<double, 36> pose_covariance{};
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  std::array<double, 36> twist_covariance{};
};

}  // namespace stlio::io
