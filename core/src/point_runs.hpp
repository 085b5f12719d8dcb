#pragma once
// Many short runs of contiguous points (a static-map region's points beyond the few it holds
// inline) in one pool. A run lives in a size class (2 to 64 points, steps of about 1.5x); when
// it fills up it moves to the next class, and the range it left goes to a free list of its class
// that later runs reuse. A run's class is thus always the smallest that holds it.
//
// Hand-written because a std::vector per run costs more than the points it holds here: a region
// keeps a few points (a float point is 12 bytes), and a vector adds a 24-byte header, a 16-byte
// heap block and up to 2x growth slack. Unlike PointLists (point_lists.hpp, one node per point)
// a run is contiguous: the static map's spacing search reads a region's points for every point
// offered near it. The pool is a ChunkedVector (chunked_vector.hpp): no doubling that briefly
// holds the old and new array, no large copy in the middle of a scan.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "chunked_vector.hpp"

namespace stlio {

class PointRuns {
 public:
  static constexpr uint32_t kMaxRun = 64;  // points in the largest class

  // Points of the run that starts at offset `first`.
  const Eigen::Vector3f* data(uint32_t first) const { return &points_[first]; }

  // Appends p to a run of `count` points at `first` in class `size_class` (count 0: a new run;
  // first and size_class are then set). Moves the run to a larger class when it is full.
  // Throws std::length_error past kMaxRun points or when 2^32 points are held.
  void append(uint32_t& first, uint8_t& size_class, uint32_t count, const Eigen::Vector3f& p);
  // Gives a run of `count` > 0 points back.
  void release(uint32_t first, uint8_t size_class);
  size_t memoryBytes() const;  // the chunks and free lists, as allocated

 private:
  static constexpr std::array<uint32_t, 10> kCapacity = {2, 4, 6, 8, 12, 16, 24, 32, 48, 64};

  Eigen::Vector3f* mutableData(uint32_t first) { return &points_[first]; }
  static uint8_t classFor(uint32_t points);  // the smallest class holding `points`
  uint32_t allocate(uint8_t size_class);

  // Every run, and the free ranges; chunks of 6 KB, growing to 192 KB.
  ChunkedVector<Eigen::Vector3f, 9, 14> points_;
  std::array<std::vector<uint32_t>, kCapacity.size()> free_;
};

}  // namespace stlio
