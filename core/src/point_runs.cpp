#include "point_runs.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace stlio {

uint8_t PointRuns::classFor(uint32_t points) {
  for (uint8_t c = 0; c < kCapacity.size(); ++c)
    if (kCapacity[c] >= points) return c;
  throw std::length_error("PointRuns: a run of " + std::to_string(points) +
                          " points exceeds the largest class (" + std::to_string(kMaxRun) + ")");
}

uint32_t PointRuns::allocate(uint8_t size_class) {
  std::vector<uint32_t>& free = free_[size_class];
  if (!free.empty()) {
    const uint32_t first = free.back();
    free.pop_back();
    return first;
  }
  const uint32_t need = kCapacity[size_class];
  // Checked first: the offsets of what is left of the last chunk must fit 32 bits as well.
  if (points_.size() + points_.roomInChunk() + need > (uint64_t{1} << 32))
    throw std::length_error("PointRuns: more than 2^32 points");
  if (points_.roomInChunk() < need) {
    // What is left of the last chunk goes to the free lists, largest classes first (every
    // capacity is even, and so is every chunk's size: nothing is lost).
    for (size_t left = points_.roomInChunk(); left >= kCapacity[0];) {
      uint8_t c = static_cast<uint8_t>(kCapacity.size() - 1);
      while (kCapacity[c] > left) --c;
      free_[c].push_back(static_cast<uint32_t>(points_.size()));
      for (uint32_t i = 0; i < kCapacity[c]; ++i) points_.emplace_back();
      left -= kCapacity[c];
    }
  }
  const uint32_t first = static_cast<uint32_t>(points_.size());
  for (uint32_t i = 0; i < need; ++i) points_.emplace_back();  // in one chunk: room checked above
  return first;
}

void PointRuns::append(uint32_t& first, uint8_t& size_class, uint32_t count,
                       const Eigen::Vector3f& p) {
  if (count == 0) {
    size_class = 0;
    first = allocate(size_class);
  } else if (count == kCapacity[size_class]) {
    const uint8_t bigger = classFor(count + 1);
    const uint32_t moved = allocate(bigger);
    std::copy_n(data(first), count, mutableData(moved));
    release(first, size_class);
    first = moved;
    size_class = bigger;
  }
  mutableData(first)[count] = p;
}

void PointRuns::release(uint32_t first, uint8_t size_class) { free_[size_class].push_back(first); }

size_t PointRuns::memoryBytes() const {
  size_t bytes = points_.memoryBytes();
  for (const std::vector<uint32_t>& free : free_) bytes += free.capacity() * sizeof(uint32_t);
  return bytes;
}

}  // namespace stlio
