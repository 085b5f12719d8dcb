#pragma once
// ROS 2 message definitions of the recorder's MCAP topics (the .msg files of ROS 2's
// common_interfaces, concatenated as rosbag2 stores them in MCAP schemas).
#include <string>

namespace stlio::record {

inline constexpr const char* kSeparator =
    "\n================================================================================\nMSG: ";

inline const std::string& pointCloud2Definition() {
  static const std::string text =
      std::string(
          "std_msgs/Header header\nuint32 height\nuint32 width\n"
          "sensor_msgs/PointField[] fields\nbool is_bigendian\nuint32 point_step\n"
          "uint32 row_step\nuint8[] data\nbool is_dense") +
      kSeparator + "std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id" + kSeparator +
      "builtin_interfaces/Time\nint32 sec\nuint32 nanosec" + kSeparator +
      "sensor_msgs/PointField\nuint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\n"
      "uint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\n"
      "uint32 offset\nuint8 datatype\nuint32 count";
  return text;
}

inline const std::string& odometryDefinition() {
  static const std::string text =
      std::string(
          "std_msgs/Header header\nstring child_frame_id\n"
          "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist") +
      kSeparator + "std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id" + kSeparator +
      "builtin_interfaces/Time\nint32 sec\nuint32 nanosec" + kSeparator +
      "geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance" +
      kSeparator +
      "geometry_msgs/Pose\ngeometry_msgs/Point position\n"
      "geometry_msgs/Quaternion orientation" +
      kSeparator + "geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z" + kSeparator +
      "geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1" + kSeparator +
      "geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\nfloat64[36] covariance" +
      kSeparator +
      "geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular" +
      kSeparator + "geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z";
  return text;
}

}  // namespace stlio::record
