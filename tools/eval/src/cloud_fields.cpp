#include "stlio/eval/cloud_fields.hpp"

#include <algorithm>
#include <cstring>

namespace stlio::eval {
namespace {

const char* typeName(uint8_t datatype) {
  switch (static_cast<io::PointFieldType>(datatype)) {
    case io::PointFieldType::kInt8:
      return "int8";
    case io::PointFieldType::kUInt8:
      return "uint8";
    case io::PointFieldType::kInt16:
      return "int16";
    case io::PointFieldType::kUInt16:
      return "uint16";
    case io::PointFieldType::kInt32:
      return "int32";
    case io::PointFieldType::kUInt32:
      return "uint32";
    case io::PointFieldType::kFloat32:
      return "float32";
    case io::PointFieldType::kFloat64:
      return "float64";
  }
  return "unknown";
}

size_t typeSize(uint8_t datatype) {
  switch (static_cast<io::PointFieldType>(datatype)) {
    case io::PointFieldType::kInt8:
    case io::PointFieldType::kUInt8:
      return 1;
    case io::PointFieldType::kInt16:
    case io::PointFieldType::kUInt16:
      return 2;
    case io::PointFieldType::kInt32:
    case io::PointFieldType::kUInt32:
    case io::PointFieldType::kFloat32:
      return 4;
    case io::PointFieldType::kFloat64:
      return 8;
  }
  return 0;
}

bool hostIsBigEndian() {
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

template <class T>
T load(const uint8_t* p, bool swap) {
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

}  // namespace

size_t cloudPointCount(const io::PointCloud2Message& cloud) {
  return static_cast<size_t>(cloud.width) * cloud.height;
}

std::string describeFields(const io::PointCloud2Message& cloud) {
  std::string out;
  for (const io::PointField& f : cloud.fields) {
    if (!out.empty()) out += ' ';
    out += f.name + ':' + typeName(f.datatype) + '@' + std::to_string(f.offset);
  }
  return out.empty() ? "(no fields)" : out;
}

bool CloudField::exists(const io::PointCloud2Message& cloud, const std::string& name) {
  return std::any_of(cloud.fields.begin(), cloud.fields.end(),
                     [&](const io::PointField& f) { return f.name == name; });
}

CloudField::CloudField(const io::PointCloud2Message& cloud, const std::string& name,
                       const std::string& cloud_name)
    : cloud_(cloud) {
  const auto it = std::find_if(cloud.fields.begin(), cloud.fields.end(),
                               [&](const io::PointField& f) { return f.name == name; });
  const std::string context = cloud_name + " (fields: " + describeFields(cloud) + ")";
  if (it == cloud.fields.end()) throw CloudFieldError(context + " has no field `" + name + "`");
  const size_t size = typeSize(it->datatype);
  if (size == 0) {
    throw CloudFieldError(context + ": field `" + name + "` has unknown datatype " +
                          std::to_string(it->datatype));
  }
  if (it->offset + size > cloud.point_step) {
    throw CloudFieldError(context + ": field `" + name + "` ends past point_step " +
                          std::to_string(cloud.point_step));
  }
  const size_t points = cloudPointCount(cloud);
  if (points > 0) {
    const size_t row_bytes = static_cast<size_t>(cloud.width) * cloud.point_step;
    const size_t needed = static_cast<size_t>(cloud.height - 1) * cloud.row_step + row_bytes;
    if (cloud.row_step < row_bytes || cloud.data.size() < needed) {
      throw CloudFieldError(context + ": " + std::to_string(cloud.data.size()) +
                            " data bytes do not hold " + std::to_string(cloud.height) + " x " +
                            std::to_string(cloud.width) + " points of " +
                            std::to_string(cloud.point_step) + " bytes (row_step " +
                            std::to_string(cloud.row_step) + ")");
    }
  }
  offset_ = it->offset;
  type_ = static_cast<io::PointFieldType>(it->datatype);
  swap_ = cloud.is_bigendian != hostIsBigEndian();
}

bool CloudField::isInteger() const {
  return type_ != io::PointFieldType::kFloat32 && type_ != io::PointFieldType::kFloat64;
}

const uint8_t* CloudField::at(size_t point) const {
  const size_t row = point / cloud_.width;
  const size_t col = point % cloud_.width;
  return cloud_.data.data() + row * cloud_.row_step + col * cloud_.point_step + offset_;
}

double CloudField::asDouble(size_t point) const {
  const uint8_t* p = at(point);
  switch (type_) {
    case io::PointFieldType::kFloat32:
      return load<float>(p, swap_);
    case io::PointFieldType::kFloat64:
      return load<double>(p, swap_);
    default:
      return static_cast<double>(asInteger(point));
  }
}

int64_t CloudField::asInteger(size_t point) const {
  const uint8_t* p = at(point);
  switch (type_) {
    case io::PointFieldType::kInt8:
      return load<int8_t>(p, swap_);
    case io::PointFieldType::kUInt8:
      return load<uint8_t>(p, swap_);
    case io::PointFieldType::kInt16:
      return load<int16_t>(p, swap_);
    case io::PointFieldType::kUInt16:
      return load<uint16_t>(p, swap_);
    case io::PointFieldType::kInt32:
      return load<int32_t>(p, swap_);
    case io::PointFieldType::kUInt32:
      return load<uint32_t>(p, swap_);
    case io::PointFieldType::kFloat32:
      return static_cast<int64_t>(load<float>(p, swap_));
    case io::PointFieldType::kFloat64:
      return static_cast<int64_t>(load<double>(p, swap_));
  }
  return 0;
}

CloudField integerField(const io::PointCloud2Message& cloud, const std::string& name,
                        const std::string& cloud_name) {
  CloudField field(cloud, name, cloud_name);
  if (!field.isInteger()) {
    throw CloudFieldError(cloud_name + ": field `" + name +
                          "` must be an integer type (fields: " + describeFields(cloud) + ")");
  }
  return field;
}

}  // namespace stlio::eval
