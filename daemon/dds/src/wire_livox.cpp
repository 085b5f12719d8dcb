// livox_ros_driver2/CustomMsg and livox_interfaces/CustomMsg: one layout, two generated types.
#include <vector>

#include "wire.hpp"

namespace stlio::dds {
namespace {

template <class Message, class Sample, class Point, class PointSeq>
Message livoxFromDds(const Sample& s) {
  Message m;
  m.header = headerFromDds(s.header);
  m.timebase = s.timebase;
  m.point_num = s.point_num;
  m.lidar_id = s.lidar_id;
  for (int i = 0; i < 3; ++i) m.rsvd[i] = s.rsvd[i];
  m.points.resize(s.points._length);
  for (uint32_t i = 0; i < s.points._length; ++i) {
    const Point& p = s.points._buffer[i];
    m.points[i] = {p.offset_time, p.x, p.y, p.z, p.reflectivity, p.tag, p.line};
  }
  return m;
}

template <class Sample, class Point, class PointSeq>
dds_return_t livoxWithSample(const io::LivoxCustomMessage& m, const SampleUse& use) {
  std::vector<Point> points(m.points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const io::LivoxPoint& p = m.points[i];
    points[i] = {p.offset_time, p.x, p.y, p.z, p.reflectivity, p.tag, p.line};
  }
  Sample s{};
  s.header = headerToDds(m.header);
  s.timebase = m.timebase;
  s.point_num = m.point_num;
  s.lidar_id = m.lidar_id;
  for (int i = 0; i < 3; ++i) s.rsvd[i] = m.rsvd[i];
  s.points = borrowed<PointSeq>(points.data(), points.size());
  return use(&s);
}

}  // namespace

const dds_topic_descriptor_t* Wire<LivoxDriver2Message>::descriptor() {
  return &livox_ros_driver2_msg_dds__CustomMsg__desc;
}
LivoxDriver2Message Wire<LivoxDriver2Message>::fromDds(const Sample& s) {
  return livoxFromDds<LivoxDriver2Message, Sample, livox_ros_driver2_msg_dds__CustomPoint_,
                      dds_sequence_livox_ros_driver2_msg_dds__CustomPoint_>(s);
}
dds_return_t Wire<LivoxDriver2Message>::withSample(const LivoxDriver2Message& m,
                                                   const SampleUse& use) {
  return livoxWithSample<Sample, livox_ros_driver2_msg_dds__CustomPoint_,
                         dds_sequence_livox_ros_driver2_msg_dds__CustomPoint_>(m, use);
}

const dds_topic_descriptor_t* Wire<LivoxInterfacesMessage>::descriptor() {
  return &livox_interfaces_msg_dds__CustomMsg__desc;
}
LivoxInterfacesMessage Wire<LivoxInterfacesMessage>::fromDds(const Sample& s) {
  return livoxFromDds<LivoxInterfacesMessage, Sample, livox_interfaces_msg_dds__CustomPoint_,
                      dds_sequence_livox_interfaces_msg_dds__CustomPoint_>(s);
}
dds_return_t Wire<LivoxInterfacesMessage>::withSample(const LivoxInterfacesMessage& m,
                                                      const SampleUse& use) {
  return livoxWithSample<Sample, livox_interfaces_msg_dds__CustomPoint_,
                         dds_sequence_livox_interfaces_msg_dds__CustomPoint_>(m, use);
}

}  // namespace stlio::dds
