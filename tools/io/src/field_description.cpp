// How the fields of a cloud are named in error messages.
#include "stlio/io/cloud_layout.hpp"

namespace stlio::io {

std::string fieldNames(const PointCloud2Message& cloud) {
  if (cloud.fields.empty()) return "none";
  std::string names;
  for (const PointField& field : cloud.fields) {
    if (!names.empty()) names += ", ";
    names += field.name;
  }
  return names;
}

std::string describeFields(const PointCloud2Message& cloud) {
  if (cloud.fields.empty()) return "(no fields)";
  std::string out;
  for (const PointField& field : cloud.fields) {
    if (!out.empty()) out += ' ';
    out += field.name + ':' + datatypeName(field.datatype) + '@' + std::to_string(field.offset);
  }
  return out;
}

const char* datatypeName(uint8_t datatype) {
  switch (static_cast<PointFieldType>(datatype)) {
    case PointFieldType::kInt8:
      return "int8";
    case PointFieldType::kUInt8:
      return "uint8";
    case PointFieldType::kInt16:
      return "int16";
    case PointFieldType::kUInt16:
      return "uint16";
    case PointFieldType::kInt32:
      return "int32";
    case PointFieldType::kUInt32:
      return "uint32";
    case PointFieldType::kFloat32:
      return "float32";
    case PointFieldType::kFloat64:
      return "float64";
  }
  return "unknown";
}

}  // namespace stlio::io
