// ROS 2 message types: sensor_msgs/Imu, sensor_msgs/PointCloud2, nav_msgs/Odometry.
#include <vector>

#include "wire.hpp"

namespace stlio::dds {
namespace {

geometry_msgs_msg_dds__Vector3_ vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vector3(const geometry_msgs_msg_dds__Vector3_& v) { return {v.x, v.y, v.z}; }
geometry_msgs_msg_dds__Quaternion_ quaternion(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
Eigen::Quaterniond quaternion(const geometry_msgs_msg_dds__Quaternion_& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}
template <size_t N>
void copyArray(const double (&from)[N], std::array<double, N>& to) {
  for (size_t i = 0; i < N; ++i) to[i] = from[i];
}
template <size_t N>
void copyArray(const std::array<double, N>& from, double (&to)[N]) {
  for (size_t i = 0; i < N; ++i) to[i] = from[i];
}

}  // namespace

io::Header headerFromDds(const std_msgs_msg_dds__Header_& header) {
  io::Header h;
  h.stamp_ns = int64_t{header.stamp.sec} * 1000000000 + header.stamp.nanosec;
  h.frame_id = fromCString(header.frame_id);
  return h;
}

std_msgs_msg_dds__Header_ headerToDds(const io::Header& header) {
  std_msgs_msg_dds__Header_ h{};
  int64_t sec = header.stamp_ns / 1000000000;
  int64_t nsec = header.stamp_ns % 1000000000;
  if (nsec < 0) {  // ROS time: nanosec is always in [0, 1e9)
    nsec += 1000000000;
    --sec;
  }
  h.stamp.sec = static_cast<int32_t>(sec);
  h.stamp.nanosec = static_cast<uint32_t>(nsec);
  h.frame_id = cString(header.frame_id);
  return h;
}

// --- sensor_msgs/Imu
const dds_topic_descriptor_t* Wire<io::ImuMessage>::descriptor() {
  return &sensor_msgs_msg_dds__Imu__desc;
}

io::ImuMessage Wire<io::ImuMessage>::fromDds(const Sample& s) {
  io::ImuMessage m;
  m.header = headerFromDds(s.header);
  m.orientation = quaternion(s.orientation);
  copyArray(s.orientation_covariance, m.orientation_covariance);
  m.angular_velocity = vector3(s.angular_velocity);
  copyArray(s.angular_velocity_covariance, m.angular_velocity_covariance);
  m.linear_acceleration = vector3(s.linear_acceleration);
  copyArray(s.linear_acceleration_covariance, m.linear_acceleration_covariance);
  return m;
}

dds_return_t Wire<io::ImuMessage>::withSample(const io::ImuMessage& m, const SampleUse& use) {
  Sample s{};
  s.header = headerToDds(m.header);
  s.orientation = quaternion(m.orientation);
  copyArray(m.orientation_covariance, s.orientation_covariance);
  s.angular_velocity = vector3(m.angular_velocity);
  copyArray(m.angular_velocity_covariance, s.angular_velocity_covariance);
  s.linear_acceleration = vector3(m.linear_acceleration);
  copyArray(m.linear_acceleration_covariance, s.linear_acceleration_covariance);
  return use(&s);
}

// --- sensor_msgs/PointCloud2
const dds_topic_descriptor_t* Wire<io::PointCloud2Message>::descriptor() {
  return &sensor_msgs_msg_dds__PointCloud2__desc;
}

io::PointCloud2Message Wire<io::PointCloud2Message>::fromDds(const Sample& s) {
  io::PointCloud2Message m;
  m.header = headerFromDds(s.header);
  m.height = s.height;
  m.width = s.width;
  m.fields.reserve(s.fields._length);
  for (uint32_t i = 0; i < s.fields._length; ++i) {
    const sensor_msgs_msg_dds__PointField_& f = s.fields._buffer[i];
    m.fields.push_back({fromCString(f.name), f.offset, f.datatype, f.count});
  }
  m.is_bigendian = s.is_bigendian;
  m.point_step = s.point_step;
  m.row_step = s.row_step;
  m.data.assign(s.data._buffer, s.data._buffer + s.data._length);
  m.is_dense = s.is_dense;
  return m;
}

dds_return_t Wire<io::PointCloud2Message>::withSample(const io::PointCloud2Message& m,
                                                      const SampleUse& use) {
  std::vector<sensor_msgs_msg_dds__PointField_> fields(m.fields.size());
  for (size_t i = 0; i < fields.size(); ++i)
    fields[i] = {cString(m.fields[i].name), m.fields[i].offset, m.fields[i].datatype,
                 m.fields[i].count};
  Sample s{};
  s.header = headerToDds(m.header);
  s.height = m.height;
  s.width = m.width;
  s.fields = borrowed<dds_sequence_sensor_msgs_msg_dds__PointField_>(fields.data(), fields.size());
  s.is_bigendian = m.is_bigendian;
  s.point_step = m.point_step;
  s.row_step = m.row_step;
  s.data = borrowed<dds_sequence_octet>(m.data.data(), m.data.size());
  s.is_dense = m.is_dense;
  return use(&s);
}

// --- nav_msgs/Odometry
const dds_topic_descriptor_t* Wire<io::OdometryMessage>::descriptor() {
  return &nav_msgs_msg_dds__Odometry__desc;
}

io::OdometryMessage Wire<io::OdometryMessage>::fromDds(const Sample& s) {
  io::OdometryMessage m;
  m.header = headerFromDds(s.header);
  m.child_frame_id = fromCString(s.child_frame_id);
  const geometry_msgs_msg_dds__Point_& p = s.pose.pose.position;
  m.position = {p.x, p.y, p.z};
  m.orientation = quaternion(s.pose.pose.orientation);
  copyArray(s.pose.covariance, m.pose_covariance);
  m.linear_velocity = vector3(s.twist.twist.linear);
  m.angular_velocity = vector3(s.twist.twist.angular);
  copyArray(s.twist.covariance, m.twist_covariance);
  return m;
}

dds_return_t Wire<io::OdometryMessage>::withSample(const io::OdometryMessage& m,
                                                   const SampleUse& use) {
  Sample s{};
  s.header = headerToDds(m.header);
  s.child_frame_id = cString(m.child_frame_id);
  s.pose.pose.position = {m.position.x(), m.position.y(), m.position.z()};
  s.pose.pose.orientation = quaternion(m.orientation);
  copyArray(m.pose_covariance, s.pose.covariance);
  s.twist.twist.linear = vector3(m.linear_velocity);
  s.twist.twist.angular = vector3(m.angular_velocity);
  copyArray(m.twist_covariance, s.twist.covariance);
  return use(&s);
}

}  // namespace stlio::dds
