#include <tbb/global_control.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "stlio/core/stability_classifier.hpp"
#include "stlio/core/temporal_moment_grid.hpp"
#include "stlio/core/temporal_window_map.hpp"

using namespace stlio;

namespace {

constexpr double kEpoch = 1.7e9;
constexpr double kPeriod = 0.1;

// The plane z = v * (t - kEpoch) over 4 m x 4 m, `frames` frames 0.1 s apart, into the window
// structures; `query` gets the points of the next frame (body = world: identity pose).
struct Scene {
  std::vector<TemporalMomentGrid> grids;
  TemporalWindowMap window{TemporalWindowMapConfig{1.5, 0.5, 100000}};
  std::vector<Eigen::Vector3d> query;
  std::vector<double> query_times;
  std::vector<const TemporalMomentGrid*> levels() const {
    std::vector<const TemporalMomentGrid*> l;
    for (const TemporalMomentGrid& g : grids) l.push_back(&g);
    return l;
  }
};

std::vector<Eigen::Vector3d> planeAt(double z, double extent, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 400; ++i) pts.emplace_back(u(rng), u(rng), z + noise(rng));
  return pts;
}

Scene movingPlane(double v, int frames, const std::vector<double>& cells, unsigned seed = 4) {
  std::mt19937 rng(seed);
  Scene s;
  for (double c : cells) s.grids.emplace_back(TemporalMomentGridConfig{1.5, c});
  for (int f = 0; f < frames; ++f) {
    const double t = kEpoch + kPeriod * f;
    const std::vector<Eigen::Vector3d> pts = planeAt(v * (t - kEpoch), 2.0, rng);
    const std::vector<double> times(pts.size(), t);
    for (TemporalMomentGrid& g : s.grids) g.insertFrame(t, pts, times);
    s.window.insertFrame(t, pts, times);
  }
  const double t = kEpoch + kPeriod * frames;
  s.query = planeAt(v * (t - kEpoch), 1.0, rng);
  s.query_times.assign(s.query.size(), t);
  return s;
}

double meanD(const StabilityClassifier& c) {
  double sum = 0;
  for (float d : c.dAbs()) sum += d;
  return sum / static_cast<double>(c.dAbs().size());
}

int countOf(const StabilityClassifier& c, Stability s) {
  int n = 0;
  for (Stability x : c.stability()) n += x == s;
  return n;
}

}  // namespace

TEST_CASE("stability: a plane moving at known speed gives |d| = v / sqrt(1 + v^2), 0 when static") {
  // Up to 1 m/s: a 1 m neighbourhood then still holds three frames of the surface.
  for (const double v : {0.0, 0.3, 0.6, 1.0}) {
    const Scene s = movingPlane(v, 10, {0.5});
    StabilityClassifier cells, nearest;
    cells.reset(s.query, s.query_times);
    cells.classify(s.levels(), Eigen::Isometry3d::Identity());
    nearest.reset(s.query, s.query_times);
    nearest.classify(s.window, Eigen::Isometry3d::Identity());
    const double expected = v / std::sqrt(1 + v * v);
    INFO("v = " << v);
    CHECK(std::abs(meanD(cells) - expected) < 0.03);
    CHECK(std::abs(meanD(nearest) - expected) < 0.03);
    const Stability want = v == 0.0 ? Stability::kStable : Stability::kUnstable;
    CHECK(countOf(cells, want) >= static_cast<int>(0.95 * s.query.size()));
    CHECK(countOf(nearest, want) >= static_cast<int>(0.95 * s.query.size()));
  }
}

TEST_CASE("stability: a newly seen surface is UNRELIABLE, not DYNAMIC") {
  // The window holds a floor at z = 0 over x, y in [-1, 1]; the scan sees a wall at x = 1.2
  // rising from it, never seen before. Its lower part shares cells with the floor, so those
  // neighbourhoods are partly filled: still no evidence of motion.
  std::mt19937 rng(5);
  TemporalMomentGrid grid(TemporalMomentGridConfig{1.5, 0.5});
  for (int f = 0; f < 10; ++f) {
    const double t = kEpoch + kPeriod * f;
    const std::vector<Eigen::Vector3d> floor = planeAt(0.0, 1.0, rng);
    grid.insertFrame(t, floor, std::vector<double>(floor.size(), t));
  }
  std::vector<Eigen::Vector3d> wall;
  std::uniform_real_distribution<double> u(-1.0, 1.0), h(0.0, 2.0);
  for (int i = 0; i < 200; ++i) wall.emplace_back(1.2, u(rng), h(rng));
  StabilityConfig config;
  config.consensus_cell = 0;  // the 4-D test alone
  StabilityClassifier c(config);
  c.reset(wall, std::vector<double>(wall.size(), kEpoch + 1.0));
  c.classify({&grid}, Eigen::Isometry3d::Identity());
  CHECK(countOf(c, Stability::kUnstable) == 0);
  CHECK(countOf(c, Stability::kUnreliable) > 100);

  // Before the window has anything, every point is unreliable.
  TemporalMomentGrid empty;
  c.reset(wall, std::vector<double>(wall.size(), kEpoch));
  c.classify({&empty}, Eigen::Isometry3d::Identity());
  CHECK(countOf(c, Stability::kUnreliable) == static_cast<int>(wall.size()));
}

TEST_CASE("stability: a static edge seen for a short while is not DYNAMIC") {
  // Floor z = 0 and wall x = 0 meeting at an edge, 3 frames (0.3 s) of history: around the
  // edge the points spread more in space than in time, so the smallest direction of a 4-D fit
  // would be time itself (|d| ~ 1) without the time-residual gate.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0), a(0.0, 1.0);
  const auto edgeScene = [&](int n) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < n; ++i) {
      pts.emplace_back(a(rng), u(rng), 0.0);
      pts.emplace_back(0.0, u(rng), a(rng));
    }
    return pts;
  };
  TemporalMomentGrid fine(TemporalMomentGridConfig{1.5, 0.5});
  TemporalMomentGrid coarse(TemporalMomentGridConfig{1.5, 2.0});
  for (int f = 0; f < 3; ++f) {
    const double t = kEpoch + kPeriod * f;
    const std::vector<Eigen::Vector3d> pts = edgeScene(200);
    const std::vector<double> times(pts.size(), t);
    fine.insertFrame(t, pts, times);
    coarse.insertFrame(t, pts, times);
  }
  const std::vector<Eigen::Vector3d> scan = edgeScene(200);
  StabilityConfig config;
  config.consensus_cell = 0;
  StabilityClassifier c(config);
  c.reset(scan, std::vector<double>(scan.size(), kEpoch + 0.3));
  c.classify({&fine, &coarse}, Eigen::Isometry3d::Identity());
  CHECK(countOf(c, Stability::kUnstable) == 0);
}

TEST_CASE("stability: the in-scan consensus carries motion onto surfaces moving along themselves") {
  // A box 6 m long moving at 1 m/s along x: its front face (normal x) shows the motion, its
  // flank (normal y) moves along itself and, away from the ends, looks static to the normal.
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto boxAt = [&](double x0) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 600; ++i) pts.emplace_back(x0 + 6.0 * u(rng), 0.0, 1.5 * u(rng));
    for (int i = 0; i < 150; ++i) pts.emplace_back(x0 + 6.0, 1.0 * u(rng), 1.5 * u(rng));
    return pts;  // flank first, then front
  };
  TemporalMomentGrid fine(TemporalMomentGridConfig{1.5, 0.5});
  for (int f = 0; f < 10; ++f) {
    const double t = kEpoch + kPeriod * f;
    const std::vector<Eigen::Vector3d> pts = boxAt(1.0 * kPeriod * f);
    fine.insertFrame(t, pts, std::vector<double>(pts.size(), t));
  }
  const std::vector<Eigen::Vector3d> scan = boxAt(1.0);
  const std::vector<double> times(scan.size(), kEpoch + 1.0);
  const auto unstableIn = [&](const StabilityClassifier& c, size_t from, size_t to) {
    int n = 0;
    for (size_t i = from; i < to; ++i) n += c.stability()[i] == Stability::kUnstable;
    return n;
  };
  StabilityConfig alone;
  alone.consensus_cell = 0;
  StabilityClassifier without(alone), with;
  without.reset(scan, times);
  without.classify({&fine}, Eigen::Isometry3d::Identity());
  with.reset(scan, times);
  with.classify({&fine}, Eigen::Isometry3d::Identity());
  INFO("flank unstable: alone " << unstableIn(without, 0, 600) << ", with consensus "
                                << unstableIn(with, 0, 600));
  CHECK(unstableIn(without, 600, scan.size()) > 100);  // the front: seen by the 4-D test itself
  // One pass extends the motion by about one 2 m block from where the normal saw it.
  CHECK(unstableIn(with, 0, 600) > unstableIn(without, 0, 600) + 15);
}

TEST_CASE(
    "stability: an object faster than a fine neighbourhood per frame needs the coarse level") {
  // 12 m/s at 10 Hz: 1.2 m per frame, so a 1 m neighbourhood holds no earlier frame of it.
  StabilityConfig config;
  config.coarse_min_frames = 1;
  const Scene fine_only = movingPlane(12.0, 10, {0.5});
  StabilityClassifier c(config);
  c.reset(fine_only.query, fine_only.query_times);
  c.classify(fine_only.levels(), Eigen::Isometry3d::Identity());
  CHECK(countOf(c, Stability::kUnreliable) == static_cast<int>(fine_only.query.size()));

  const Scene both = movingPlane(12.0, 10, {0.5, 2.0});
  c.reset(both.query, both.query_times);
  c.classify(both.levels(), Eigen::Isometry3d::Identity());
  CHECK(countOf(c, Stability::kUnstable) > static_cast<int>(0.9 * both.query.size()));
  CHECK(meanD(c) > 0.9);
}

TEST_CASE("stability: the answer follows the pose iterate; unchanged poses cost no fits") {
  const Scene s = movingPlane(0.0, 10, {0.5});
  SECTION("cells") {
    StabilityClassifier c;
    c.reset(s.query, s.query_times);
    c.classify(s.levels(), Eigen::Isometry3d::Identity());
    const StabilityCounts first = c.counts();
    const double aligned = meanD(c);
    CHECK(first.stable == static_cast<int>(s.query.size()));
    c.classify(s.levels(), Eigen::Isometry3d::Identity());
    CHECK(c.counts().fits == first.fits);  // nothing moved: every answer reused
    // In a neighbourhood of a hundred points the query itself weighs little: 0.3 m off the
    // plane tilts the fit a little; 1 m off, the scan is in other cells, where the window has
    // nothing, and is unreliable. Back at the right pose, the first answer returns exactly.
    Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
    off.translation().z() = 0.3;
    c.classify(s.levels(), off);
    CHECK(c.counts().fits > first.fits);
    CHECK(meanD(c) > aligned + 0.01);
    off.translation().z() = 1.0;
    c.classify(s.levels(), off);
    CHECK(countOf(c, Stability::kUnreliable) == static_cast<int>(s.query.size()));
    c.classify(s.levels(), Eigen::Isometry3d::Identity());
    CHECK(meanD(c) == Approx(aligned).margin(1e-6));
  }
  SECTION("nearest") {
    // With twenty neighbours the query weighs more: 0.3 m off, much of the static plane looks
    // moving (this is what the paper's joint classification corrects as the pose converges).
    Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
    off.translation().z() = 0.3;
    StabilityClassifier c;
    c.reset(s.query, s.query_times);
    c.classify(s.window, off);
    CHECK(countOf(c, Stability::kUnstable) > static_cast<int>(0.4 * s.query.size()));
    c.classify(s.window, Eigen::Isometry3d::Identity());
    CHECK(countOf(c, Stability::kStable) >= static_cast<int>(0.95 * s.query.size()));
  }
}

TEST_CASE("stability: the result does not depend on the thread count") {
  const Scene s = movingPlane(0.7, 12, {0.25, 0.5, 2.0});
  const auto run = [&](size_t threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    StabilityClassifier c;
    c.reset(s.query, s.query_times);
    c.classify(s.levels(), Eigen::Isometry3d::Identity());
    return std::make_pair(c.dAbs(), c.stability());
  };
  const auto one = run(1);
  const auto four = run(4);
  CHECK(one.first == four.first);
  CHECK(one.second == four.second);
}

namespace {

// A road z = 0 over x in [-3, 3] seen for `frames` frames, the first of which also holds a
// vertical face x = 0 over it (y in [-3, 3], z in [0, 1.5]) with the road beyond it hidden:
// what a vehicle leaves as it drives off. The query is the road of the next frame near the face.
Scene uncoveredRoad(int frames) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0), h(0.0, 1.5);
  std::normal_distribution<double> noise(0.0, 0.01);
  Scene s;
  s.grids.emplace_back(TemporalMomentGridConfig{1.5, 0.5});
  for (int f = 0; f < frames; ++f) {
    const double t = kEpoch + kPeriod * f;
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 1500; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), noise(rng));
      if (f > 0 || p.x() < 0) pts.push_back(p);
    }
    if (f == 0)
      for (int i = 0; i < 800; ++i) pts.emplace_back(noise(rng), u(rng), h(rng));
    s.grids.front().insertFrame(t, pts, std::vector<double>(pts.size(), t));
  }
  std::uniform_real_distribution<double> near(-0.6, 0.6);
  for (int i = 0; i < 300; ++i) s.query.emplace_back(near(rng), 0.5 * u(rng), noise(rng));
  s.query_times.assign(s.query.size(), kEpoch + kPeriod * frames);
  return s;
}

}  // namespace

TEST_CASE("stability: the road a vehicle uncovers is judged against its own surface") {
  const Scene road = uncoveredRoad(5);
  StabilityConfig plain;
  plain.consensus_cell = 0;
  StabilityClassifier without(plain);
  without.reset(road.query, road.query_times);
  without.classify(road.levels(), Eigen::Isometry3d::Identity());
  StabilityConfig own = plain;
  own.surface_tolerance = 0.1;
  StabilityClassifier with(own);
  with.reset(road.query, road.query_times);
  with.classify(road.levels(), Eigen::Isometry3d::Identity());
  const int n = static_cast<int>(road.query.size());
  INFO("unstable: window " << countOf(without, Stability::kUnstable) << ", own surface "
                           << countOf(with, Stability::kUnstable) << " of " << n);
  CHECK(countOf(without, Stability::kUnstable) > n / 4);  // the face's pass tilts the 4-D fit
  CHECK(countOf(with, Stability::kUnstable) < n / 50);
  CHECK(countOf(with, Stability::kStable) > 9 * n / 10);
}

TEST_CASE("stability: a surface moving along its normal stays unstable against its own surface") {
  // Its earlier frames lie off its current plane: too few are left to call it stable.
  StabilityConfig own;
  own.consensus_cell = 0;
  own.surface_tolerance = 0.1;
  for (double v : {0.3, 0.5, 1.0, 3.0}) {
    const Scene s = movingPlane(v, 10, {0.5, 2.0});
    StabilityClassifier c(own);
    c.reset(s.query, s.query_times);
    c.classify(s.levels(), Eigen::Isometry3d::Identity());
    INFO("v = " << v);
    CHECK(countOf(c, Stability::kStable) == 0);
    // At 3 m/s the fine neighbourhood's few frames leave it unreliable, with or without.
    if (v <= 1.0) CHECK(countOf(c, Stability::kUnstable) > static_cast<int>(0.9 * s.query.size()));
  }
}
