#include "stlio/io/cloud_build.hpp"

namespace stlio::io {

PointField makeField(const std::string& name, uint32_t offset, PointFieldType type,
                     uint32_t count) {
  PointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = static_cast<uint8_t>(type);
  field.count = count;
  return field;
}

PointCloud2Message makeCloud(const std::vector<PointField>& fields, uint32_t point_step,
                             uint32_t width, uint32_t height, uint32_t row_padding) {
  PointCloud2Message msg;
  msg.height = height;
  msg.width = width;
  msg.fields = fields;
  msg.is_bigendian = false;
  msg.point_step = point_step;
  msg.row_step = width * point_step + row_padding;
  msg.data.assign(static_cast<size_t>(msg.row_step) * height, 0);
  msg.is_dense = true;
  return msg;
}

size_t pointByteOffset(const PointCloud2Message& msg, size_t point_index) {
  if (msg.width == 0) throw std::out_of_range("pointByteOffset: cloud has width 0");
  const size_t row = point_index / msg.width;
  const size_t col = point_index % msg.width;
  return row * msg.row_step + col * msg.point_step;
}

uint32_t fieldOffset(const PointCloud2Message& msg, const std::string& name) {
  for (const PointField& field : msg.fields) {
    if (field.name == name) return field.offset;
  }
  throw std::out_of_range("cloud has no field '" + name + "'");
}

}  // namespace stlio::io
