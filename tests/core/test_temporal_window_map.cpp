#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "stlio/core/temporal_window_map.hpp"

using namespace stlio;

namespace {

struct RefPoint {
  Eigen::Vector3d p;
  double t;
  uint64_t frame;
  uint32_t index;
};

// Frames of random points in a 4 m cube; every 7th point repeats an earlier frame's point so
// that distance ties (broken by insertion order) actually occur.
struct RandomScene {
  std::vector<std::vector<Eigen::Vector3d>> points;
  std::vector<std::vector<double>> times;
  std::vector<double> frame_times;
};

RandomScene randomScene(int frames, int per_frame, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  RandomScene s;
  for (int f = 0; f < frames; ++f) {
    const double ft = 1.7e9 + 0.1 * f;
    s.frame_times.push_back(ft);
    s.points.emplace_back();
    s.times.emplace_back();
    for (int i = 0; i < per_frame; ++i) {
      Eigen::Vector3d p(u(rng), u(rng), u(rng));
      if (f > 0 && i % 7 == 0) p = s.points[f - 1][i];
      s.points.back().push_back(p);
      s.times.back().push_back(ft + 1e-4 * i);
    }
  }
  return s;
}

std::vector<Neighbour> bruteForce(const std::vector<RefPoint>& all, const Eigen::Vector3d& q,
                                  double radius, size_t max) {
  std::vector<Neighbour> out;
  for (const RefPoint& r : all) {  // `all` is in insertion order: stable_sort keeps ties so
    const double d2 = (r.p - q).squaredNorm();
    if (d2 <= radius * radius) out.push_back(Neighbour{r.p, r.t, r.frame, r.index, d2});
  }
  std::stable_sort(out.begin(), out.end(), [](const Neighbour& a, const Neighbour& b) {
    return a.squared_distance < b.squared_distance;
  });
  if (out.size() > max) out.resize(max);
  return out;
}

void requireSame(const std::vector<Neighbour>& a, const std::vector<Neighbour>& b) {
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].frame_id == b[i].frame_id);
    CHECK(a[i].index == b[i].index);
    CHECK(a[i].point == b[i].point);
    CHECK(a[i].time == b[i].time);
    CHECK(a[i].squared_distance == b[i].squared_distance);
  }
}

}  // namespace

TEST_CASE("temporal window map: expiry is counted in seconds, whole frames") {
  for (const double rate : {10.0, 20.0}) {
    TemporalWindowMap map(TemporalWindowMapConfig{1.5, 0.5, 100000});
    const int frames = static_cast<int>(3.0 * rate);
    for (int f = 0; f < frames; ++f) {
      const double ft = 100.0 + f / rate;
      map.insertFrame(ft, {Eigen::Vector3d(0.01 * f, 0, 0), Eigen::Vector3d(0, 0.01 * f, 0)},
                      {ft, ft + 0.001});
    }
    const double now = 100.0 + (frames - 1) / rate + 0.01;  // just after the last frame
    map.expire(now);
    // Kept: frames at or after now - 1.5 s, whatever the rate.
    int expected = 0;
    for (int f = 0; f < frames; ++f) expected += (100.0 + f / rate >= now - 1.5) ? 1 : 0;
    CHECK(map.frameCount() == static_cast<size_t>(expected));
    CHECK(map.pointCount() == 2u * expected);
    CHECK(map.oldestFrameTime() >= now - 1.5);
    CHECK(map.oldestFrameTime() < now - 1.5 + 1.0 / rate);

    std::vector<Neighbour> out;
    map.radiusNeighbours(Eigen::Vector3d::Zero(), 10.0, 1000, out);
    CHECK(out.size() == 2u * expected);
    for (const Neighbour& n : out) CHECK(n.time >= now - 1.5);
  }
}

TEST_CASE("temporal window map: a point cap drops the oldest frames first") {
  TemporalWindowMap map(TemporalWindowMapConfig{100.0, 0.5, 1000});
  std::vector<Eigen::Vector3d> pts(300, Eigen::Vector3d(1, 2, 3));
  std::vector<double> times(300, 0.0);
  for (int f = 0; f < 10; ++f) {
    map.insertFrame(f, pts, times);
    CHECK(map.pointCount() <= 1000u);
  }
  CHECK(map.frameCount() == 3u);  // 3 x 300 fits, a fourth would not
  CHECK(map.oldestFrameTime() == 7.0);

  // A frame larger than the cap on its own keeps its first max_points points.
  std::vector<Eigen::Vector3d> big(1500, Eigen::Vector3d(0, 0, 0));
  map.insertFrame(20.0, big, std::vector<double>(1500, 20.0));
  CHECK(map.frameCount() == 1u);
  CHECK(map.pointCount() == 1000u);
}

TEST_CASE("temporal window map: neighbours match brute force, same set, same order") {
  const RandomScene s = randomScene(25, 400, 7);
  TemporalWindowMap map(TemporalWindowMapConfig{1.5, 0.5, 6000});
  std::vector<RefPoint> all;
  std::vector<Neighbour> out;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.2, 2.2);
  for (size_t f = 0; f < s.points.size(); ++f) {
    const uint64_t id = map.insertFrame(s.frame_times[f], s.points[f], s.times[f]);
    for (uint32_t i = 0; i < s.points[f].size(); ++i)
      all.push_back(RefPoint{s.points[f][i], s.times[f][i], id, i});
    map.expire(s.frame_times[f]);
    // What the map should still hold: its last frameCount() frames.
    const uint64_t oldest = id + 1 - map.frameCount();
    all.erase(
        std::remove_if(all.begin(), all.end(), [&](const RefPoint& r) { return r.frame < oldest; }),
        all.end());
    REQUIRE(map.pointCount() == all.size());
    for (int k = 0; k < 20; ++k) {
      // Queries at existing points too, where distance-zero ties between frames occur.
      const Eigen::Vector3d q = k % 4 == 0 ? s.points[f][static_cast<size_t>(k * 7)]
                                           : Eigen::Vector3d(u(rng), u(rng), u(rng));
      for (const double radius : {0.3, 0.5, 1.2}) {  // below, at and above the cell size
        for (const size_t max : {size_t{1}, size_t{30}, size_t{100000}}) {
          map.radiusNeighbours(q, radius, max, out);
          requireSame(out, bruteForce(all, q, radius, max));
        }
      }
    }
  }
}

TEST_CASE("temporal window map: queries are deterministic and skip non-finite input") {
  const RandomScene s = randomScene(12, 300, 3);
  TemporalWindowMap a, b;
  for (size_t f = 0; f < s.points.size(); ++f) {
    a.insertFrame(s.frame_times[f], s.points[f], s.times[f]);
    b.insertFrame(s.frame_times[f], s.points[f], s.times[f]);
  }
  a.expire(s.frame_times.back());
  b.expire(s.frame_times.back());
  std::vector<Neighbour> oa, ob, oa2;
  for (const auto& q : s.points.back()) {
    a.radiusNeighbours(q, 0.5, 20, oa);
    b.radiusNeighbours(q, 0.5, 20, ob);
    a.radiusNeighbours(q, 0.5, 20, oa2);
    requireSame(oa, ob);
    requireSame(oa, oa2);
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  TemporalWindowMap m;
  m.insertFrame(1.0, {{0, 0, 0}, {nan, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}}, {1.0, 1.0, nan, 1.0});
  CHECK(m.pointCount() == 2u);
  m.radiusNeighbours(Eigen::Vector3d(nan, 0, 0), 1.0, 10, oa);
  CHECK(oa.empty());
  m.radiusNeighbours(Eigen::Vector3d::Zero(), 1.0, 10, oa);
  REQUIRE(oa.size() == 2u);
  CHECK(oa[1].point.x() == 0.2);
  CHECK(oa[1].index == 1u);  // indices count stored points only
}

TEST_CASE("temporal window map: rejects bad configuration and input") {
  CHECK_THROWS_AS(TemporalWindowMap(TemporalWindowMapConfig{0.0, 0.5, 10}), std::invalid_argument);
  CHECK_THROWS_AS(TemporalWindowMap(TemporalWindowMapConfig{1.5, 0.0, 10}), std::invalid_argument);
  CHECK_THROWS_AS(TemporalWindowMap(TemporalWindowMapConfig{1.5, 0.5, 0}), std::invalid_argument);
  TemporalWindowMap m;
  CHECK_THROWS_AS(m.insertFrame(1.0, {{0, 0, 0}}, {}), std::invalid_argument);
  m.insertFrame(2.0, {}, {});
  CHECK_THROWS_AS(m.insertFrame(1.0, {}, {}), std::invalid_argument);  // time went backwards
  CHECK(m.frameCount() == 1u);
}
