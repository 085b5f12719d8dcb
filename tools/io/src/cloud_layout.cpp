#include "cloud_layout.hpp"

#include <cmath>
#include <set>

#include "stlio/io/cloud_build.hpp"
#include "stlio/io/point_cloud_decode.hpp"

namespace stlio::io::detail {
namespace {

uint64_t fieldEnd(const PointField& field) {
  return uint64_t{field.offset} + uint64_t{field.count} * pointFieldTypeSize(field.datatype);
}

std::string describe(const PointField& field) {
  return "'" + field.name + "' (offset " + std::to_string(field.offset) + ", " +
         datatypeName(field.datatype) + " x" + std::to_string(field.count) + ")";
}

void checkFields(const PointCloud2Message& cloud) {
  std::set<std::string> seen;
  for (const PointField& field : cloud.fields) {
    if (pointFieldTypeSize(field.datatype) == 0) {
      throw DecodeError("field '" + field.name + "' has unknown datatype code " +
                        std::to_string(field.datatype) + " (sensor_msgs/PointField knows 1..8)");
    }
    if (field.count == 0) {
      throw DecodeError("field " + describe(field) + " has count 0");
    }
    if (fieldEnd(field) > cloud.point_step) {
      throw DecodeError("point_step " + std::to_string(cloud.point_step) +
                        " is smaller than the end of field " + describe(field) + " at byte " +
                        std::to_string(fieldEnd(field)));
    }
    if (!seen.insert(field.name).second) {
      throw DecodeError("field '" + field.name + "' appears twice (fields: " + fieldNames(cloud) +
                        ")");
    }
  }
  std::vector<const PointField*> by_offset;
  for (const PointField& field : cloud.fields) by_offset.push_back(&field);
  std::sort(by_offset.begin(), by_offset.end(),
            [](const PointField* a, const PointField* b) { return a->offset < b->offset; });
  for (size_t i = 1; i < by_offset.size(); ++i) {
    const PointField& prev = *by_offset[i - 1];
    const PointField& cur = *by_offset[i];
    if (fieldEnd(prev) > cur.offset) {
      throw DecodeError("fields " + describe(prev) + " and " + describe(cur) + " overlap: bytes " +
                        std::to_string(cur.offset) + ".." + std::to_string(fieldEnd(prev) - 1) +
                        " belong to both");
    }
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (seen.count(axis) == 0) {
      throw DecodeError(std::string("cloud has no '") + axis +
                        "' field (fields: " + fieldNames(cloud) + ")");
    }
  }
}

void checkSizes(const PointCloud2Message& cloud) {
  const uint64_t min_row = uint64_t{cloud.width} * cloud.point_step;
  if (cloud.row_step < min_row) {
    throw DecodeError("row_step " + std::to_string(cloud.row_step) + " is smaller than width " +
                      std::to_string(cloud.width) + " x point_step " +
                      std::to_string(cloud.point_step) + " = " + std::to_string(min_row));
  }
  const uint64_t expected = uint64_t{cloud.height} * cloud.row_step;
  if (cloud.data.size() != expected) {
    throw DecodeError("data size " + std::to_string(cloud.data.size()) +
                      " bytes does not match height " + std::to_string(cloud.height) +
                      " x row_step " + std::to_string(cloud.row_step) + " = " +
                      std::to_string(expected) +
                      (cloud.data.size() < expected ? " (truncated cloud)" : " (extra bytes)"));
  }
}

}  // namespace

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

CloudLayout::CloudLayout(const PointCloud2Message& cloud)
    : fields_(&cloud.fields),
      data_(cloud.data.data()),
      point_step_(cloud.point_step),
      row_step_(cloud.row_step),
      swap_(cloud.is_bigendian != hostIsBigEndian()) {
  checkFields(cloud);
  checkSizes(cloud);
}

const PointField* CloudLayout::find(const std::string& name) const {
  for (const PointField& field : *fields_) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

std::optional<FieldAccess> CloudLayout::field(const std::string& name) const {
  const PointField* found = find(name);
  if (found == nullptr) return std::nullopt;
  return FieldAccess(*found, swap_);
}

std::optional<FieldAccess> CloudLayout::firstField(std::initializer_list<const char*> names) const {
  for (const char* name : names) {
    if (auto access = field(name)) return access;
  }
  return std::nullopt;
}

std::string fieldNames(const PointCloud2Message& cloud) {
  if (cloud.fields.empty()) return "none";
  std::string names;
  for (const PointField& field : cloud.fields) {
    if (!names.empty()) names += ", ";
    names += field.name;
  }
  return names;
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

}  // namespace stlio::io::detail
