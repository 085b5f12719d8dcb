#include "stlio/io/messages.hpp"

namespace stlio::io {

size_t pointFieldTypeSize(uint8_t datatype) {
  switch (static_cast<PointFieldType>(datatype)) {
    case PointFieldType::kInt8:
    case PointFieldType::kUInt8:
      return 1;
    case PointFieldType::kInt16:
    case PointFieldType::kUInt16:
      return 2;
    case PointFieldType::kInt32:
    case PointFieldType::kUInt32:
    case PointFieldType::kFloat32:
      return 4;
    case PointFieldType::kFloat64:
      return 8;
  }
  return 0;
}

}  // namespace stlio::io
