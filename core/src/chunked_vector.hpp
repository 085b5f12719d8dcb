#pragma once
// A vector that grows by chunks: the first of 2^FirstBits elements, each next one twice the one
// before up to 2^MaxBits, and from there on all of 2^MaxBits. Growing moves no element: no
// doubling that holds the old and the new array at once and copies every element in the middle
// of a scan (for the static map's regions, tens of MB after an hour), and an element's address
// stays valid. Elements are constructed as they are appended, so a chunk's pages become resident
// only as it fills. Chunks grow large because jemalloc gives each large allocation one page
// more than asked (opt.cache_oblivious): a quarter more for a 16 KB chunk, under 2 % for 256 KB.
// Indexing costs a branch, a bit scan and a load from a chunk table small enough to stay in
// cache. Hand-written: std::deque's chunks are 512 bytes (eight regions), so its table
// would be as large as a cache and indexing it a miss of its own.
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace stlio {

template <class T, int FirstBits, int MaxBits>
class ChunkedVector {
  static_assert(0 < FirstBits && FirstBits <= MaxBits && MaxBits < 32, "ChunkedVector: bits");
  static_assert(std::is_trivially_destructible_v<T>, "ChunkedVector: never destroys elements");

 public:
  ChunkedVector() = default;
  // A moved-from vector is empty.
  ChunkedVector(ChunkedVector&& o) noexcept
      : chunks_(std::move(o.chunks_)),
        size_(std::exchange(o.size_, 0)),
        capacity_(std::exchange(o.capacity_, 0)) {}
  ChunkedVector& operator=(ChunkedVector&& o) noexcept {
    chunks_ = std::move(o.chunks_);
    o.chunks_.clear();
    size_ = std::exchange(o.size_, 0);
    capacity_ = std::exchange(o.capacity_, 0);
    return *this;
  }

  T& operator[](size_t i) {
    const auto [chunk, offset] = locate(i);
    return chunks_[chunk].get()[offset];
  }
  const T& operator[](size_t i) const {
    const auto [chunk, offset] = locate(i);
    return chunks_[chunk].get()[offset];
  }
  size_t size() const { return size_; }
  size_t capacity() const { return capacity_; }
  // Elements that can be appended before a new chunk is needed: a run of at most that many
  // appended now is contiguous.
  size_t roomInChunk() const { return capacity_ - size_; }
  // Bytes allocated: the chunks and their table.
  size_t memoryBytes() const {
    return capacity_ * sizeof(T) + chunks_.capacity() * sizeof(chunks_[0]);
  }

  // Appends a value-initialised element; returns it.
  T& emplace_back() {
    if (size_ == capacity_) {
      const size_t n = chunkSize(chunks_.size());
      chunks_.emplace_back(
          static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{alignof(T)})));
      capacity_ += n;
    }
    T& t = (*this)[size_];
    ::new (static_cast<void*>(&t)) T();
    ++size_;
    return t;
  }

  template <class F>
  void forEach(const F& f) const {
    for (size_t i = 0; i < size_; ++i) f((*this)[i]);
  }

 private:
  static constexpr size_t kFirst = size_t{1} << FirstBits, kMax = size_t{1} << MaxBits;
  static constexpr size_t kDoubling = MaxBits - FirstBits;  // chunks smaller than kMax
  static constexpr size_t kDoublingEnd = kMax - kFirst;     // the elements they hold

  static size_t chunkSize(size_t chunk) { return chunk < kDoubling ? kFirst << chunk : kMax; }
  // Chunk c < kDoubling holds elements kFirst (2^c - 1) .. kFirst (2^(c+1) - 1) - 1.
  static std::pair<size_t, size_t> locate(size_t i) {
    if (i >= kDoublingEnd) {
      const size_t j = i - kDoublingEnd;
      return {kDoubling + (j >> MaxBits), j & (kMax - 1)};
    }
    const size_t c = 63 - static_cast<size_t>(__builtin_clzll((i >> FirstBits) + 1));
    return {c, i - ((kFirst << c) - kFirst)};
  }

  struct Free {
    void operator()(T* p) const { ::operator delete (p, std::align_val_t{alignof(T)}); }
  };
  std::vector<std::unique_ptr<T, Free>> chunks_;
  size_t size_ = 0, capacity_ = 0;
};

}  // namespace stlio
