// Validation of a PointCloud2 layout: everything the per-point reads rely on is checked here.
#include "stlio/io/cloud_layout.hpp"

#include <set>

#include "stlio/io/cloud_build.hpp"  // detail::hostIsBigEndian

namespace stlio::io {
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

CloudLayout::CloudLayout(const PointCloud2Message& cloud)
    : fields_(&cloud.fields),
      data_(cloud.data.data()),
      width_(cloud.width),
      height_(cloud.height),
      point_step_(cloud.point_step),
      row_step_(cloud.row_step),
      swap_(cloud.is_bigendian != detail::hostIsBigEndian()) {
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

}  // namespace stlio::io
