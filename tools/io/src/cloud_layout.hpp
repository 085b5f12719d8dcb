#pragma once
// Internal: validated byte layout of a PointCloud2 and typed access to its fields. Every check the
// decoder promises (datatype codes, field extents, overlaps, sizes) happens once here, so the
// per-point loop can read without bounds checks.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::io::detail {

// Reads the first element of one field of a point as a number, honouring the cloud's byte order.
class FieldAccess {
 public:
  FieldAccess(const PointField& field, bool swap_bytes)
      : offset_(field.offset), datatype_(field.datatype), swap_(swap_bytes) {}

  double asDouble(const uint8_t* point) const;
  // Exact for the integer datatypes; float datatypes are rounded (callers check finiteness first).
  int64_t asInt64(const uint8_t* point) const;
  bool isInteger() const;
  // float32 without a double round trip, so that coordinates are copied bit-exactly.
  float asFloat(const uint8_t* point) const;

 private:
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

class CloudLayout {
 public:
  // Throws DecodeError naming the problem and the numbers involved.
  explicit CloudLayout(const PointCloud2Message& cloud);

  std::optional<FieldAccess> field(const std::string& name) const;
  // The first of `names` that the cloud has.
  std::optional<FieldAccess> firstField(std::initializer_list<const char*> names) const;
  bool has(const std::string& name) const { return find(name) != nullptr; }

  const uint8_t* point(uint32_t row, uint32_t col) const {
    return data_ + static_cast<size_t>(row) * row_step_ + static_cast<size_t>(col) * point_step_;
  }

 private:
  const PointField* find(const std::string& name) const;

  const std::vector<PointField>* fields_;
  const uint8_t* data_;
  uint32_t point_step_;
  uint32_t row_step_;
  bool swap_;
};

// "x, y, z, intensity": the field names, for error messages.
std::string fieldNames(const PointCloud2Message& cloud);
const char* datatypeName(uint8_t datatype);  // "float32", ... or "unknown"

}  // namespace stlio::io::detail
