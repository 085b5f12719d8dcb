#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "stlio/core/spatio_temporal_normal.hpp"
#include "stlio/core/temporal_window_map.hpp"

using namespace stlio;

namespace {

constexpr double kEpoch = 1.7e9;  // absolute times, as from a sensor clock

// The plane z = v * (t - kEpoch) + noise, seen in `frames` frames 0.1 s apart, 100 points per
// frame over 2 m x 2 m (about what a 0.3 m voxel filter leaves), put into a 1.5 s window map.
TemporalWindowMap movingPlane(double v, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  TemporalWindowMap map(TemporalWindowMapConfig{1.5, 0.5, 100000});
  for (int f = 0; f < frames; ++f) {
    const double t = kEpoch + 0.1 * f;
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> times;
    for (int i = 0; i < 100; ++i) {
      pts.emplace_back(u(rng), u(rng), v * (t - kEpoch) + noise(rng));
      times.push_back(t);
    }
    map.insertFrame(t, pts, times);
  }
  return map;
}

// |d| at query points of the newest frame (where the pipeline asks), over several queries.
std::vector<SpatioTemporalNormal> normalsOnPlane(double v, const SpatioTemporalNormalConfig& c) {
  const TemporalWindowMap map = movingPlane(v, 10, 5);
  const double t = kEpoch + 0.9;
  std::vector<SpatioTemporalNormal> res;
  std::vector<Neighbour> nb;
  for (int k = 0; k < 25; ++k) {
    const Eigen::Vector3d q(-0.5 + 0.25 * (k % 5), -0.5 + 0.25 * (k / 5), v * 0.9);
    map.radiusNeighbours(q, 1.0, 30, nb);
    res.push_back(spatioTemporalNormal(q, t, nb, c));
  }
  return res;
}

std::vector<Neighbour> gridFrames(int frames, int per_frame, double dt) {
  std::vector<Neighbour> nb;
  for (int f = 0; f < frames; ++f)
    for (int i = 0; i < per_frame; ++i)
      nb.push_back(Neighbour{Eigen::Vector3d(0.1 * (i % 4) - 0.15, 0.1 * (i / 4) - 0.15, 0),
                             kEpoch + dt * f, static_cast<uint64_t>(f), static_cast<uint32_t>(i),
                             0.0});
  return nb;
}

}  // namespace

TEST_CASE("spatio-temporal normal: a static plane gives d ~ 0") {
  for (const SpatioTemporalNormal& n : normalsOnPlane(0.0, {})) {
    REQUIRE(n.reliable);
    CHECK(n.d_abs < 0.05);
    CHECK(std::abs(n.normal(2)) > 0.99);  // the spatial part is the plane's normal
    CHECK(n.neighbours == 30);
    CHECK(n.frames >= 3);
    CHECK_FALSE(isUnstable(n));
  }
}

TEST_CASE("spatio-temporal normal: a plane moving along its normal gives v / sqrt(1 + v^2)") {
  for (const double v : {1.0, 0.5}) {
    const double expected = v / std::sqrt(1.0 + v * v);  // 0.707, 0.447
    for (const SpatioTemporalNormal& n : normalsOnPlane(v, {})) {
      REQUIRE(n.reliable);
      CHECK(std::abs(n.d_abs - expected) < 0.05);
      CHECK(n.normal.norm() == Approx(1.0));
      CHECK(isUnstable(n));
    }
  }
  // The time scale s trades seconds for metres: |d| = (v/s) / sqrt(1 + (v/s)^2).
  SpatioTemporalNormalConfig c;
  c.time_scale = 2.0;
  for (const SpatioTemporalNormal& n : normalsOnPlane(1.0, c))
    CHECK(std::abs(n.d_abs - 0.5 / std::sqrt(1.25)) < 0.05);
}

TEST_CASE("spatio-temporal normal: neighbourhoods that cannot show motion are unreliable") {
  const Eigen::Vector3d q(0, 0, 0);
  const double qt = kEpoch + 0.3;

  // All neighbours from one frame: a new surface, not a moving one.
  SpatioTemporalNormal n = spatioTemporalNormal(q, qt, gridFrames(1, 16, 0.1));
  CHECK_FALSE(n.reliable);
  CHECK(n.frames == 1);
  CHECK(n.neighbours == 16);
  CHECK_FALSE(isUnstable(n, 0.1));

  // Too few neighbours (9 < 10), though from 3 frames.
  n = spatioTemporalNormal(q, qt, gridFrames(3, 3, 0.1));
  CHECK_FALSE(n.reliable);
  CHECK(n.neighbours == 9);
  CHECK(n.frames == 3);

  // Three frame ids but one time stamp: no time spread.
  n = spatioTemporalNormal(q, kEpoch, gridFrames(3, 16, 0.0));
  CHECK_FALSE(n.reliable);

  // Enough of everything: reliable and static.
  n = spatioTemporalNormal(q, qt, gridFrames(3, 16, 0.1));
  REQUIRE(n.reliable);
  CHECK(n.frames == 3);
  CHECK(n.d_abs < 1e-6);

  // The distance gate: the same neighbours pushed 2 m away no longer count.
  std::vector<Neighbour> far = gridFrames(3, 16, 0.1);
  for (Neighbour& f : far) f.point.x() += 2.0;
  n = spatioTemporalNormal(q, qt, far);
  CHECK_FALSE(n.reliable);
  CHECK(n.neighbours == 0);
}

TEST_CASE("spatio-temporal normal: the query point is part of the fit") {
  // Neighbours on z = 0 in three frames; a query 0.2 m off the plane tilts the fit, which it
  // could not if only the neighbours were used.
  const std::vector<Neighbour> nb = gridFrames(3, 16, 0.1);
  const SpatioTemporalNormal on = spatioTemporalNormal({0, 0, 0}, kEpoch + 0.3, nb);
  const SpatioTemporalNormal off = spatioTemporalNormal({0, 0, 0.2}, kEpoch + 0.3, nb);
  REQUIRE(on.reliable);
  REQUIRE(off.reliable);
  CHECK(on.d_abs < 1e-6);
  CHECK(off.d_abs > 0.05);
}
