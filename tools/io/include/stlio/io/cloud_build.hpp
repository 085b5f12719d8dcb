#pragma once
// Building PointCloud2 messages with an explicit byte layout, so that the simulator and the tests
// can emit exactly what a given driver emits (offsets, padding, point_step) instead of a packed
// layout of our choosing. Example (Velodyne): fields x y z intensity float32 @0/4/8/12, ring uint16
// @16, time float32 @18, point_step 22.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::io {

PointField makeField(const std::string& name, uint32_t offset, PointFieldType type,
                     uint32_t count = 1);

// A little-endian cloud of height x width points, data zero-filled. row_step = width * point_step
// + row_padding (row_padding > 0 only to test readers against padded rows). Does not validate the
// layout: decodePointCloud2 does, and tests need to build bad clouds too.
PointCloud2Message makeCloud(const std::vector<PointField>& fields, uint32_t point_step,
                             uint32_t width, uint32_t height = 1, uint32_t row_padding = 0);

// Byte offset of point `point_index` (row-major, row = index / width) in msg.data.
size_t pointByteOffset(const PointCloud2Message& msg, size_t point_index);

// Offset of the named field; throws std::out_of_range when absent.
uint32_t fieldOffset(const PointCloud2Message& msg, const std::string& name);

namespace detail {
// Copies a value's bytes in little-endian order whatever the host's byte order.
inline bool hostIsBigEndian() {
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}
inline void copyLittleEndian(uint8_t* dst, const uint8_t* src, size_t n) {
  if (hostIsBigEndian()) {
    for (size_t i = 0; i < n; ++i) dst[i] = src[n - 1 - i];
  } else {
    std::memcpy(dst, src, n);
  }
}
}  // namespace detail

// Writes `value` (its exact C++ type decides the width: pass float for float32, uint16_t for
// uint16...) at field_offset of point point_index. Throws std::out_of_range outside msg.data.
template <class T>
void setField(PointCloud2Message& msg, size_t point_index, uint32_t field_offset, T value) {
  static_assert(std::is_arithmetic_v<T>, "PointCloud2 fields are numbers");
  const size_t at = pointByteOffset(msg, point_index) + field_offset;
  if (at + sizeof(T) > msg.data.size()) {
    throw std::out_of_range("setField: byte " + std::to_string(at) + "+" +
                            std::to_string(sizeof(T)) + " is outside the cloud's " +
                            std::to_string(msg.data.size()) + " data bytes");
  }
  detail::copyLittleEndian(msg.data.data() + at, reinterpret_cast<const uint8_t*>(&value),
                           sizeof(T));
}

// Reads back what setField wrote (same type, same little-endian layout).
template <class T>
T getField(const PointCloud2Message& msg, size_t point_index, uint32_t field_offset) {
  static_assert(std::is_arithmetic_v<T>, "PointCloud2 fields are numbers");
  const size_t at = pointByteOffset(msg, point_index) + field_offset;
  if (at + sizeof(T) > msg.data.size()) {
    throw std::out_of_range("getField: byte " + std::to_string(at) + " is outside the cloud");
  }
  T value{};
  detail::copyLittleEndian(reinterpret_cast<uint8_t*>(&value), msg.data.data() + at, sizeof(T));
  return value;
}

}  // namespace stlio::io
