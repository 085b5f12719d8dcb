#pragma once
// Named fields of a sensor_msgs/PointCloud2, read through its PointField list whatever the layout
// (offsets, padding, row_step, byte order). The decoder, the PCD reader and the evaluator all read
// clouds through this one class, so they accept and reject the same clouds. Every check happens
// once, when the CloudLayout is built, so that the per-point reads need no bounds checks:
//
//   const CloudLayout layout(cloud);           // throws DecodeError
//   const FieldAccess x = *layout.field("x");  // x, y and z are guaranteed to exist
//   for (size_t i = 0; i < layout.pointCount(); ++i) use(x.asFloat(layout.point(i)));
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "stlio/io/messages.hpp"
#include "stlio/io/point_cloud_decode.hpp"  // DecodeError

namespace stlio::io {

// Reads the first element of one field of a point as a number, honouring the cloud's byte order.
// Only a CloudLayout hands these out: it has checked that the field lies inside every point.
class FieldAccess {
 public:
  double asDouble(const uint8_t* point) const;
  // Exact for the integer datatypes; float datatypes are rounded (callers check finiteness first).
  int64_t asInt64(const uint8_t* point) const;
  bool isInteger() const;
  // float32 without a double round trip, so that coordinates are copied bit-exactly.
  float asFloat(const uint8_t* point) const;

 private:
  friend class CloudLayout;
  FieldAccess(const PointField& field, bool swap_bytes)
      : offset_(field.offset), datatype_(field.datatype), swap_(swap_bytes) {}

  template <class T>
  T load(const uint8_t* point) const {
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, point + offset_, sizeof(T));
    if (swap_) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  uint32_t offset_;
  uint8_t datatype_;
  bool swap_;
};

// The validated byte layout of one cloud. It points into the cloud, which must outlive it.
class CloudLayout {
 public:
  // Throws DecodeError naming the problem and the numbers involved: an unknown datatype code, a
  // count of 0, a field ending past point_step, duplicate or overlapping fields, no x, y or z
  // field, row_step < width x point_step, data size != height x row_step.
  explicit CloudLayout(const PointCloud2Message& cloud);
  // A temporary cloud would leave the layout pointing at freed bytes.
  explicit CloudLayout(const PointCloud2Message&& cloud) = delete;

  std::optional<FieldAccess> field(const std::string& name) const;
  // The first of `names` that the cloud has (drivers spell e.g. the ring "ring" or "line").
  std::optional<FieldAccess> firstField(std::initializer_list<const char*> names) const;
  bool has(const std::string& name) const { return find(name) != nullptr; }

  size_t pointCount() const { return static_cast<size_t>(width_) * height_; }
  const uint8_t* point(uint32_t row, uint32_t col) const {
    return data_ + static_cast<size_t>(row) * row_step_ + static_cast<size_t>(col) * point_step_;
  }
  // By row-major index (row = index / width, as Scan::points index them): how the evaluator
  // matches points between two clouds, whatever their height. index < pointCount().
  const uint8_t* point(size_t index) const {
    return data_ + index / width_ * row_step_ + index % width_ * point_step_;
  }

 private:
  const PointField* find(const std::string& name) const;

  const std::vector<PointField>* fields_;
  const uint8_t* data_;
  uint32_t width_;
  uint32_t height_;
  uint32_t point_step_;
  uint32_t row_step_;
  bool swap_;
};

// For error messages. fieldNames: "x, y, z, intensity" (or "none"); describeFields adds what a
// reader needs to see why a field was refused: "x:float32@0 y:float32@4 ..." (or "(no fields)").
std::string fieldNames(const PointCloud2Message& cloud);
std::string describeFields(const PointCloud2Message& cloud);
const char* datatypeName(uint8_t datatype);  // "float32", ... or "unknown"

}  // namespace stlio::io
