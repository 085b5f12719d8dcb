#pragma once
// A vector that grows by fixed chunks of 2^Bits elements. Growing moves no element: no doubling
// that holds the old and the new array at once and copies every element in the middle of a scan
// (for the static map's regions, tens of MB after an hour), and the resident set follows the
// elements held, not a power of two. Indexing costs one more load, from a chunk table small
// enough to stay in cache. Hand-written: std::deque's chunks are 512 bytes (eight regions), so
// its table would be as large as a cache and indexing it a miss of its own.
#include <cstddef>
#include <memory>
#include <vector>

namespace stlio {

template <class T, int Bits>
class ChunkedVector {
 public:
  static constexpr size_t kChunk = size_t{1} << Bits;

  T& operator[](size_t i) { return chunks_[i >> Bits][i & (kChunk - 1)]; }
  const T& operator[](size_t i) const { return chunks_[i >> Bits][i & (kChunk - 1)]; }
  size_t size() const { return size_; }
  size_t capacity() const { return chunks_.size() * kChunk; }
  // Bytes allocated: the chunks and their table.
  size_t memoryBytes() const {
    return chunks_.size() * kChunk * sizeof(T) + chunks_.capacity() * sizeof(chunks_[0]);
  }

  // Appends a default-constructed element; returns it.
  T& emplace_back() {
    if (size_ == capacity()) chunks_.emplace_back(new T[kChunk]);
    return (*this)[size_++];
  }

  template <class F>
  void forEach(const F& f) const {
    for (size_t i = 0; i < size_; ++i) f((*this)[i]);
  }

 private:
  std::vector<std::unique_ptr<T[]>> chunks_;
  size_t size_ = 0;
};

}  // namespace stlio
