#include "ros_convert.hpp"

#include <algorithm>

namespace stlio::io::ros_convert {
namespace {

template <class Vec>
Eigen::Vector3d fromRosVector(const Vec& v) {
  return {v.x, v.y, v.z};
}
template <class Vec>
void toRosVector(const Eigen::Vector3d& v, Vec& out) {
  out.x = v.x();
  out.y = v.y();
  out.z = v.z();
}
Eigen::Quaterniond fromRosQuaternion(const geometry_msgs::Quaternion& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}
geometry_msgs::Quaternion toRosQuaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion out;
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  out.w = q.w();
  return out;
}
template <class Dst, class Src>
void copyArray(const Src& src, Dst& dst) {
  std::copy(src.begin(), src.end(), dst.begin());
}

}  // namespace

ros::Time toRosTime(int64_t ns, const std::string& what) {
  constexpr int64_t kMaxNs = (int64_t{1} << 32) * 1000000000 - 1;
  if (ns < 0 || ns > kMaxNs) {
    throw BagError(what + ": time " + std::to_string(ns) +
                   " ns is outside what a ROS 1 time can hold (0 .. 2^32 s)");
  }
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(ns));
  return t;
}

Header fromRos(const std_msgs::Header& header) {
  Header out;
  out.stamp_ns = static_cast<int64_t>(header.stamp.toNSec());
  out.frame_id = header.frame_id;
  return out;
}

std_msgs::Header toRos(const Header& header, uint32_t seq) {
  std_msgs::Header out;
  out.seq = seq;
  out.stamp = toRosTime(header.stamp_ns, "header stamp");
  out.frame_id = header.frame_id;
  return out;
}

ImuMessage fromRos(const sensor_msgs::Imu& msg) {
  ImuMessage out;
  out.header = fromRos(msg.header);
  out.orientation = fromRosQuaternion(msg.orientation);
  copyArray(msg.orientation_covariance, out.orientation_covariance);
  out.angular_velocity = fromRosVector(msg.angular_velocity);
  copyArray(msg.angular_velocity_covariance, out.angular_velocity_covariance);
  out.linear_acceleration = fromRosVector(msg.linear_acceleration);
  copyArray(msg.linear_acceleration_covariance, out.linear_acceleration_covariance);
  return out;
}

sensor_msgs::Imu toRos(const ImuMessage& msg, uint32_t seq) {
  sensor_msgs::Imu out;
  out.header = toRos(msg.header, seq);
  out.orientation = toRosQuaternion(msg.orientation);
  copyArray(msg.orientation_covariance, out.orientation_covariance);
  toRosVector(msg.angular_velocity, out.angular_velocity);
  copyArray(msg.angular_velocity_covariance, out.angular_velocity_covariance);
  toRosVector(msg.linear_acceleration, out.linear_acceleration);
  copyArray(msg.linear_acceleration_covariance, out.linear_acceleration_covariance);
  return out;
}

PointCloud2Message fromRos(const sensor_msgs::PointCloud2& msg) {
  PointCloud2Message out;
  out.header = fromRos(msg.header);
  out.height = msg.height;
  out.width = msg.width;
  out.fields.reserve(msg.fields.size());
  for (const sensor_msgs::PointField& f : msg.fields) {
    out.fields.push_back({f.name, f.offset, f.datatype, f.count});
  }
  out.is_bigendian = msg.is_bigendian != 0;
  out.point_step = msg.point_step;
  out.row_step = msg.row_step;
  out.data = msg.data;
  out.is_dense = msg.is_dense != 0;
  return out;
}

sensor_msgs::PointCloud2 toRos(const PointCloud2Message& msg, uint32_t seq) {
  sensor_msgs::PointCloud2 out;
  out.header = toRos(msg.header, seq);
  out.height = msg.height;
  out.width = msg.width;
  out.fields.reserve(msg.fields.size());
  for (const PointField& f : msg.fields) {
    sensor_msgs::PointField field;
    field.name = f.name;
    field.offset = f.offset;
    field.datatype = f.datatype;
    field.count = f.count;
    out.fields.push_back(field);
  }
  out.is_bigendian = msg.is_bigendian;
  out.point_step = msg.point_step;
  out.row_step = msg.row_step;
  out.data = msg.data;
  out.is_dense = msg.is_dense;
  return out;
}

OdometryMessage fromRos(const nav_msgs::Odometry& msg) {
  OdometryMessage out;
  out.header = fromRos(msg.header);
  out.child_frame_id = msg.child_frame_id;
  out.position = fromRosVector(msg.pose.pose.position);
  out.orientation = fromRosQuaternion(msg.pose.pose.orientation);
  copyArray(msg.pose.covariance, out.pose_covariance);
  out.linear_velocity = fromRosVector(msg.twist.twist.linear);
  out.angular_velocity = fromRosVector(msg.twist.twist.angular);
  copyArray(msg.twist.covariance, out.twist_covariance);
  return out;
}

nav_msgs::Odometry toRos(const OdometryMessage& msg, uint32_t seq) {
  nav_msgs::Odometry out;
  out.header = toRos(msg.header, seq);
  out.child_frame_id = msg.child_frame_id;
  toRosVector(msg.position, out.pose.pose.position);
  out.pose.pose.orientation = toRosQuaternion(msg.orientation);
  copyArray(msg.pose_covariance, out.pose.covariance);
  toRosVector(msg.linear_velocity, out.twist.twist.linear);
  toRosVector(msg.angular_velocity, out.twist.twist.angular);
  copyArray(msg.twist_covariance, out.twist.covariance);
  return out;
}

}  // namespace stlio::io::ros_convert
