// The static map's storage pieces (core/src, private to the core): ChunkedVector and PointRuns.
#include <catch2/catch.hpp>

#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "chunked_vector.hpp"
#include "point_runs.hpp"

using namespace stlio;

TEST_CASE("chunked vector: elements keep their values and addresses across chunks") {
  // Chunks of 4, 8, 16, then 16 each: indices 0-3, 4-11, 12-27, 28-43, ...
  ChunkedVector<uint32_t, 2, 4> v;
  std::vector<const uint32_t*> addresses;
  for (uint32_t i = 0; i < 100; ++i) {
    CHECK(v.emplace_back() == 0);  // value-initialised
    v[i] = i * 7 + 1;
    addresses.push_back(&v[i]);
  }
  REQUIRE(v.size() == 100);
  CHECK(v.capacity() == 108);  // 4 + 8 + 16 + 5 x 16
  CHECK(v.roomInChunk() == 8);
  for (uint32_t i = 0; i < 100; ++i) {
    REQUIRE(v[i] == i * 7 + 1);
    REQUIRE(&v[i] == addresses[i]);
  }
  // Neighbours within a chunk are contiguous: a run taken within roomInChunk() is one array.
  CHECK(&v[5] == &v[4] + 1);
  CHECK(&v[27] == &v[12] + 15);
  CHECK(&v[43] == &v[28] + 15);
  size_t seen = 0;
  v.forEach([&](const uint32_t& x) { seen += x == seen * 7 + 1; });
  CHECK(seen == 100);
}

TEST_CASE("chunked vector: a moved-from vector is empty and can grow again") {
  ChunkedVector<uint32_t, 2, 4> a;
  for (uint32_t i = 0; i < 30; ++i) a.emplace_back() = i;
  ChunkedVector<uint32_t, 2, 4> b(std::move(a));
  REQUIRE(b.size() == 30);
  CHECK(b[29] == 29);
  CHECK(a.size() == 0);
  CHECK(a.capacity() == 0);
  a.emplace_back() = 7;
  CHECK(a[0] == 7);
  a = std::move(b);
  REQUIRE(a.size() == 30);
  CHECK(a[17] == 17);
  CHECK(b.size() == 0);
  CHECK(b.memoryBytes() == 0);
}

TEST_CASE("point runs: runs keep their points as they grow, move and are reused") {
  PointRuns runs;
  const auto point = [](int run, int i) { return Eigen::Vector3f(run, i, 0.5f * i); };
  // Eight runs grown one point at a time in turn, to 60 points each: every class, each move.
  std::vector<uint32_t> first(8);
  std::vector<uint8_t> size_class(8);
  for (int i = 0; i < 60; ++i)
    for (int r = 0; r < 8; ++r) runs.append(first[r], size_class[r], i, point(r, i));
  const auto check = [&](int r, int n) {
    const Eigen::Vector3f* p = runs.data(first[r]);
    for (int i = 0; i < n; ++i) REQUIRE(p[i] == point(r, i));
  };
  for (int r = 0; r < 8; ++r) check(r, 60);
  const size_t grown = runs.memoryBytes();

  // Released runs are reused: the same runs again take no new chunk (the smallest is 512 points,
  // 6 KB); only a free list may have grown.
  for (int r = 0; r < 8; ++r) runs.release(first[r], size_class[r]);
  for (int i = 0; i < 60; ++i)
    for (int r = 0; r < 8; ++r) runs.append(first[r], size_class[r], i, point(r, i));
  for (int r = 0; r < 8; ++r) check(r, 60);
  CHECK(runs.memoryBytes() < grown + 512 * sizeof(Eigen::Vector3f));

  // A run's class is the smallest that holds it: 13 points in the class of 16 (the 12 full).
  uint32_t thirteen = 0;
  uint8_t thirteen_class = 0;
  runs.release(first[0], size_class[0]);
  for (int i = 0; i < 13; ++i) runs.append(thirteen, thirteen_class, i, point(9, i));
  CHECK(thirteen_class == 5);  // 2 4 6 8 12 [16]
  const Eigen::Vector3f* p = runs.data(thirteen);
  for (int i = 0; i < 13; ++i) REQUIRE(p[i] == point(9, i));

  uint32_t full = 0;
  uint8_t full_class = 0;
  for (uint32_t i = 0; i < PointRuns::kMaxRun; ++i) runs.append(full, full_class, i, point(11, i));
  CHECK_THROWS_AS(runs.append(full, full_class, PointRuns::kMaxRun, point(11, 64)),
                  std::length_error);
}
