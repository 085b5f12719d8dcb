// The estimator against input a live sensor can produce: a scan that ends before the previous
// one (clock jitter, reordered delivery) must not stop the dynamic-aware pipeline.
#include <catch2/catch.hpp>

#include <cmath>

#include "stlio/core/lio.hpp"

using namespace stlio;

namespace {

// A static 20 m x 20 m x 4 m room seen from its centre, as one sweep ending at `end`.
Scan roomScan(double end, uint32_t seed) {
  Scan s;
  s.start_time = end - 0.1;
  s.end_time = end;
  uint32_t index = 0;
  uint32_t state = seed * 2654435761u + 1;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1u << 24);
  };
  for (int i = 0; i < 6000; ++i) {
    const double u = next() * 20 - 10, h = next() * 4 - 1.5;
    Eigen::Vector3d p;
    switch (i % 5) {
      case 0:
        p = {u, next() * 20 - 10, -1.5};
        break;  // floor
      case 1:
        p = {10, u, h};
        break;
      case 2:
        p = {-10, u, h};
        break;
      case 3:
        p = {u, 10, h};
        break;
      default:
        p = {u * 0.5, -10, h};
        break;
    }
    ScanPoint q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    q.time = 0.1 * i / 6000.0;
    q.index = index++;
    s.points.push_back(q);
  }
  s.input_point_count = index;
  s.end_time = s.start_time + s.points.back().time;
  return s;
}

}  // namespace

TEST_CASE("a scan ending before the previous one is processed, not an error") {
  Lio lio(LioConfig{});  // joint mode by default
  for (int k = 0; k <= 600; ++k) {
    ImuSample s;
    s.time = 0.005 * k;
    s.linear_acceleration = Eigen::Vector3d(0, 0, kStandardGravity);
    lio.addImu(s);
  }
  std::vector<double> ends;
  for (int k = 0; k < 15; ++k) ends.push_back(1.2 + 0.1 * k);
  ends.insert(ends.begin() + 10, ends[9] - 0.03);  // out of order
  std::vector<ScanResult> results;
  uint32_t seed = 1;
  for (double end : ends) {
    lio.addScan(roomScan(end, seed++));
    while (lio.ready()) REQUIRE_NOTHROW(results.push_back(lio.processNext()));
  }
  REQUIRE(results.size() == ends.size());
  for (const ScanResult& r : results) {
    REQUIRE(r.has_pose);
    CHECK(r.world_T_body.translation().norm() < 0.05);  // the sensor never moved
  }
}
