#pragma once
// Reading named PointCloud2 fields through the message's field list, whatever the layout
// (offsets, padding, row_step, byte order). Small on purpose: the evaluator needs x y z and a few
// integer fields, not the decoder's time conventions.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "stlio/io/messages.hpp"

namespace stlio::eval {

class CloudFieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// width * height.
size_t cloudPointCount(const io::PointCloud2Message& cloud);
// "x:float32@0 y:float32@4 ..." for error messages.
std::string describeFields(const io::PointCloud2Message& cloud);

class CloudField {
 public:
  // Throws CloudFieldError naming `cloud_name`, the field and the fields found when the field is
  // absent, has an unknown datatype, lies outside point_step, or the data is shorter than the
  // layout says.
  CloudField(const io::PointCloud2Message& cloud, const std::string& name,
             const std::string& cloud_name);
  // True when the cloud has a field of that name.
  static bool exists(const io::PointCloud2Message& cloud, const std::string& name);

  io::PointFieldType type() const { return type_; }
  bool isInteger() const;
  double asDouble(size_t point) const;
  int64_t asInteger(size_t point) const;  // integer fields only (checked at construction use)

 private:
  const uint8_t* at(size_t point) const;

  const io::PointCloud2Message& cloud_;
  uint32_t offset_ = 0;
  io::PointFieldType type_ = io::PointFieldType::kUInt8;
  bool swap_ = false;
};

// Throws CloudFieldError unless the named field is an integer field (the labels must be).
CloudField integerField(const io::PointCloud2Message& cloud, const std::string& name,
                        const std::string& cloud_name);

}  // namespace stlio::eval
