#pragma once
// Internal: plain stlio::io structs <-> ROS 1 message types. Only bag_reader.cpp and
// bag_writer.cpp include this (and with it the ROS headers).
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>

#include "ros_livox_msg.hpp"
#include "stlio/io/bag.hpp"

namespace stlio::io::ros_convert {

// Throws BagError (naming `what`) for times a ROS 1 time cannot hold (negative, >= 2^32 s).
ros::Time toRosTime(int64_t ns, const std::string& what);

Header fromRos(const std_msgs::Header& header);
std_msgs::Header toRos(const Header& header, uint32_t seq);

ImuMessage fromRos(const sensor_msgs::Imu& msg);
sensor_msgs::Imu toRos(const ImuMessage& msg, uint32_t seq);

PointCloud2Message fromRos(const sensor_msgs::PointCloud2& msg);
sensor_msgs::PointCloud2 toRos(const PointCloud2Message& msg, uint32_t seq);

OdometryMessage fromRos(const nav_msgs::Odometry& msg);
nav_msgs::Odometry toRos(const OdometryMessage& msg, uint32_t seq);

template <LivoxDriver D>
LivoxCustomMessage fromRos(const ros_livox::CustomMsg<D>& msg) {
  LivoxCustomMessage out;
  out.header = fromRos(msg.header);
  out.timebase = msg.timebase;
  out.point_num = msg.point_num;
  out.lidar_id = msg.lidar_id;
  out.rsvd = msg.rsvd;
  out.points.reserve(msg.points.size());
  for (const ros_livox::CustomPoint& p : msg.points) {
    out.points.push_back({p.offset_time, p.x, p.y, p.z, p.reflectivity, p.tag, p.line});
  }
  return out;
}

template <LivoxDriver D>
ros_livox::CustomMsg<D> toRos(const LivoxCustomMessage& msg, uint32_t seq) {
  ros_livox::CustomMsg<D> out;
  out.header = toRos(msg.header, seq);
  out.timebase = msg.timebase;
  out.point_num = msg.point_num;
  out.lidar_id = msg.lidar_id;
  out.rsvd = msg.rsvd;
  out.points.reserve(msg.points.size());
  for (const LivoxPoint& p : msg.points) {
    out.points.push_back({p.offset_time, p.x, p.y, p.z, p.reflectivity, p.tag, p.line});
  }
  return out;
}

}  // namespace stlio::io::ros_convert
