// Typed reads of one PointCloud2 field, for every sensor_msgs/PointField datatype.
#include <cmath>

#include "stlio/io/cloud_layout.hpp"

namespace stlio::io {

double FieldAccess::asDouble(const uint8_t* point) const {
  switch (static_cast<PointFieldType>(datatype_)) {
    case PointFieldType::kInt8:
      return load<int8_t>(point);
    case PointFieldType::kUInt8:
      return load<uint8_t>(point);
    case PointFieldType::kInt16:
      return load<int16_t>(point);
    case PointFieldType::kUInt16:
      return load<uint16_t>(point);
    case PointFieldType::kInt32:
      return load<int32_t>(point);
    case PointFieldType::kUInt32:
      return load<uint32_t>(point);
    case PointFieldType::kFloat32:
      return load<float>(point);
    case PointFieldType::kFloat64:
      return load<double>(point);
  }
  return 0.0;  // unreachable: CloudLayout rejected unknown codes
}

int64_t FieldAccess::asInt64(const uint8_t* point) const {
  switch (static_cast<PointFieldType>(datatype_)) {
    case PointFieldType::kInt8:
      return load<int8_t>(point);
    case PointFieldType::kUInt8:
      return load<uint8_t>(point);
    case PointFieldType::kInt16:
      return load<int16_t>(point);
    case PointFieldType::kUInt16:
      return load<uint16_t>(point);
    case PointFieldType::kInt32:
      return load<int32_t>(point);
    case PointFieldType::kUInt32:
      return load<uint32_t>(point);
    case PointFieldType::kFloat32:
      return std::llround(load<float>(point));
    case PointFieldType::kFloat64:
      return std::llround(load<double>(point));
  }
  return 0;
}

bool FieldAccess::isInteger() const {
  return datatype_ != static_cast<uint8_t>(PointFieldType::kFloat32) &&
         datatype_ != static_cast<uint8_t>(PointFieldType::kFloat64);
}

float FieldAccess::asFloat(const uint8_t* point) const {
  if (datatype_ == static_cast<uint8_t>(PointFieldType::kFloat32)) return load<float>(point);
  return static_cast<float>(asDouble(point));
}

}  // namespace stlio::io
