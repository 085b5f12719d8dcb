#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "stlio/core/temporal_moment_grid.hpp"

using namespace stlio;

namespace {

constexpr double kEpoch = 1.7e9;

struct Stored {
  Eigen::Vector3d p;
  double t;
  int frame;
};

// The neighbourhood by brute force: points whose cell lies in the 2 x 2 x 2 block around q.
NeighbourhoodMoments bruteForce(const std::vector<Stored>& pts, const Eigen::Vector3d& q,
                                double query_time, double cell, double time_scale) {
  NeighbourhoodMoments m;
  m.origin = q;
  m.query_time = query_time;
  const Eigen::Vector3d base = ((q.array() / cell) - 0.5).floor();
  std::vector<int> frames;
  for (const Stored& s : pts) {
    const Eigen::Vector3d c = (s.p.array() / cell).floor();
    if (((c - base).array() < 0).any() || ((c - base).array() > 1).any()) continue;
    Eigen::Vector4d v;
    v.head<3>() = s.p - q;
    v(3) = time_scale * (s.t - query_time);
    m.sum += v;
    m.sum_outer += v * v.transpose();
    ++m.neighbours;
    if (std::find(frames.begin(), frames.end(), s.frame) == frames.end()) frames.push_back(s.frame);
  }
  m.frames = static_cast<int>(frames.size());
  return m;
}

void checkSame(const NeighbourhoodMoments& a, const NeighbourhoodMoments& b, double tol) {
  CHECK(a.neighbours == b.neighbours);
  CHECK(a.frames == b.frames);
  CHECK((a.sum - b.sum).cwiseAbs().maxCoeff() < tol);
  CHECK((a.sum_outer - b.sum_outer).cwiseAbs().maxCoeff() < tol);
}

}  // namespace

TEST_CASE("moment grid: neighbourhood moments equal a brute-force sum, before and after expiry") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0), dt(0.0, 0.1);
  const double cell = 0.5;
  TemporalMomentGrid grid(TemporalMomentGridConfig{1.0, cell});
  std::vector<Stored> kept;
  std::vector<std::vector<Stored>> frames;
  for (int f = 0; f < 25; ++f) {
    const double ft = kEpoch + 0.1 * f;
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> times;
    frames.emplace_back();
    for (int i = 0; i < 400; ++i) {
      pts.emplace_back(u(rng), u(rng), u(rng));
      times.push_back(ft - dt(rng));
      frames.back().push_back(Stored{pts.back(), times.back(), f});
    }
    grid.expire(ft);
    grid.insertFrame(ft, pts, times);
  }
  // Frames kept: frame time >= now - 1.0 s, i.e. frames 14..24 (11 frames).
  grid.expire(kEpoch + 2.4);
  CHECK(grid.frameCount() == 11);
  for (int f = 14; f < 25; ++f) kept.insert(kept.end(), frames[f].begin(), frames[f].end());
  CHECK(grid.pointCount() == kept.size());
  std::uniform_real_distribution<double> uq(-2.5, 2.5);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d q(uq(rng), uq(rng), uq(rng));
    const double qt = kEpoch + 2.45;
    checkSame(grid.moments(q, qt, 1.0), bruteForce(kept, q, qt, cell, 1.0), 1e-7);
    checkSame(grid.moments(q, qt, 2.5), bruteForce(kept, q, qt, cell, 2.5), 1e-7);
  }
}

TEST_CASE("moment grid: the window drops frames older than W seconds, whatever the rate") {
  TemporalMomentGrid grid(TemporalMomentGridConfig{1.5, 0.5});
  const std::vector<Eigen::Vector3d> pts{{0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}};
  // 20 Hz: 1.5 s hold 31 frames (those at now - 1.5 s and later).
  for (int f = 0; f <= 100; ++f) {
    const double t = kEpoch + 0.05 * f;
    grid.expire(t);
    grid.insertFrame(t, pts, {t, t});
  }
  CHECK(grid.frameCount() == 31);
  CHECK(grid.pointCount() == 62);
  // Nothing for a while: everything expires, and the cells are freed.
  grid.expire(kEpoch + 100);
  CHECK(grid.frameCount() == 0);
  CHECK(grid.pointCount() == 0);
  CHECK(grid.cellCount() == 0);
  CHECK(grid.moments({0.1, 0.1, 0.1}, kEpoch + 100, 1.0).neighbours == 0);
}

TEST_CASE("moment grid: hours of a static surface do not drift the moments") {
  // The same 50 points every 0.1 s for 2 hours at an epoch time; only the last 1.5 s count.
  const double cell = 0.5;
  TemporalMomentGrid grid(TemporalMomentGridConfig{1.5, cell});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(100.0, 101.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(u(rng), u(rng), 20.0 + 0.01 * i);
  std::vector<Stored> last;
  const int frames = 72000;
  for (int f = 0; f < frames; ++f) {
    const double t = kEpoch + 0.1 * f;
    grid.expire(t);
    grid.insertFrame(t, pts, std::vector<double>(pts.size(), t));
    if (f >= frames - 16)
      for (const Eigen::Vector3d& p : pts) last.push_back(Stored{p, t, f});
  }
  const double now = kEpoch + 0.1 * (frames - 1);
  const Eigen::Vector3d q(100.5, 100.5, 20.2);
  checkSame(grid.moments(q, now, 1.0), bruteForce(last, q, now, cell, 1.0), 1e-6);
}

TEST_CASE("moment grid: rejects bad configuration and input, skips non-finite points") {
  CHECK_THROWS_AS(TemporalMomentGrid(TemporalMomentGridConfig{0.0, 0.5}), std::invalid_argument);
  CHECK_THROWS_AS(TemporalMomentGrid(TemporalMomentGridConfig{1.0, -1.0}), std::invalid_argument);
  TemporalMomentGrid grid;
  CHECK_THROWS_AS(grid.insertFrame(kEpoch, {{0, 0, 0}}, {}), std::invalid_argument);
  grid.insertFrame(kEpoch, {{0, 0, 0}, {NAN, 0, 0}, {1, 1, 1}}, {kEpoch, kEpoch, INFINITY});
  CHECK(grid.pointCount() == 1);
  CHECK_THROWS_AS(grid.insertFrame(kEpoch - 1, {}, {}), std::invalid_argument);
  CHECK_FALSE(grid.cellOf({NAN, 0, 0}).has_value());
  CHECK(grid.moments({NAN, 0, 0}, kEpoch, 1.0).neighbours == 0);
}

TEST_CASE(
    "moment grid: exact moments when a frame returns to its cells after thousands of others") {
  // Insertion remembers recent cells in a small cache: a cell evicted from it while the frame
  // still accumulates its share must be found again, and expiry must remove all of it.
  const double cell = 0.5;
  TemporalMomentGrid grid(TemporalMomentGridConfig{1.0, cell});
  std::vector<Stored> kept;
  for (int f = 0; f < 3; ++f) {
    const double ft = kEpoch + 0.1 * f;
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> times;
    for (int pass = 0; pass < 3; ++pass)  // 3 passes over 40 x 40 x 2 = 3200 cells
      for (int x = 0; x < 40; ++x)
        for (int y = 0; y < 40; ++y)
          for (int z = 0; z < 2; ++z) {
            pts.emplace_back((x + 0.2 + 0.3 * pass) * cell, (y + 0.5) * cell, (z + 0.4) * cell);
            times.push_back(ft - 0.01 * pass);
            kept.push_back(Stored{pts.back(), times.back(), f});
          }
    grid.insertFrame(ft, pts, times);
  }
  CHECK(grid.cellCount() == 3200);
  CHECK(grid.pointCount() == kept.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uq(0.3, 19.7);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d q(uq(rng), uq(rng), 0.5);
    const double qt = kEpoch + 0.25;
    checkSame(grid.moments(q, qt, 1.0), bruteForce(kept, q, qt, cell, 1.0), 1e-7);
  }
  grid.expire(kEpoch + 1.15);  // frames 0 and 1 go: each had exactly one share per cell
  CHECK(grid.frameCount() == 1);
  CHECK(grid.pointCount() == kept.size() / 3);
  CHECK(grid.cellCount() == 3200);
}

TEST_CASE("moment grid: memory follows the window, not the busiest time it ever held") {
  // A grid that saw the sensor stand still for a minute (every cell with a full window of
  // shares) and then move on holds about what a grid that only saw the motion holds.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 20.0);
  const auto frameAt = [&](double x0, int n) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(x0 + u(rng), u(rng), 0.1 * u(rng));
    return pts;
  };
  const TemporalMomentGridConfig config{1.5, 0.5};
  TemporalMomentGrid busy(config), fresh(config);
  double t = kEpoch;
  for (int f = 0; f < 600; ++f, t += 0.1) {  // 60 s standing still
    const auto pts = frameAt(0.0, 4000);
    busy.insertFrame(t, pts, std::vector<double>(pts.size(), t));
    busy.expire(t);
  }
  const size_t standing = busy.memoryBytes();
  for (int f = 0; f < 100; ++f, t += 0.1) {  // then 10 s moving on at 10 m/s
    const auto pts = frameAt(1000.0 + f, 4000);
    const std::vector<double> times(pts.size(), t);
    busy.insertFrame(t, pts, times);
    busy.expire(t);
    fresh.insertFrame(t, pts, times);
    fresh.expire(t);
  }
  CHECK(busy.frameCount() == fresh.frameCount());
  CHECK(busy.cellCount() == fresh.cellCount());
  INFO("standing " << standing << " B, after moving on " << busy.memoryBytes() << " B, fresh "
                   << fresh.memoryBytes() << " B");
  CHECK(busy.memoryBytes() < 1.25 * fresh.memoryBytes());
}

TEST_CASE("moment grid: frame counts follow expiry, with fewer and more than 64 frames live") {
  // popOldestFrame clears the oldest frame's bit directly while fewer than 64 frames are live,
  // and gathers the bits again from the live shares once they alias: both must give the count
  // of distinct frame bits (frame id mod 64) among the cell block's live points.
  for (const double window : {3.0, 6.35, 6.45, 9.0}) {  // 31, 64, 65 and 91 frames at 10 Hz
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    std::bernoulli_distribution present(0.6);  // a cell misses some frames
    TemporalMomentGrid grid(TemporalMomentGridConfig{window, 0.5});
    std::vector<Stored> all;
    const Eigen::Vector3d q(0.5, 0.5, 0.5);  // the block of cells [0, 1)^3
    for (int f = 0; f < 160; ++f) {
      const double t = kEpoch + 0.1 * f;
      std::vector<Eigen::Vector3d> pts;
      std::vector<double> times;
      for (int i = 0; i < 8; ++i) {
        if (!present(rng)) continue;
        pts.emplace_back(u(rng), u(rng), u(rng));
        times.push_back(t);
        all.push_back(Stored{pts.back(), t, f});
      }
      grid.expire(t);
      grid.insertFrame(t, pts, times);
      std::vector<bool> bits(64, false);
      int neighbours = 0;
      for (const Stored& s : all) {
        if (s.t < t - window) continue;
        bits[static_cast<size_t>(s.frame % 64)] = true;
        ++neighbours;
      }
      const NeighbourhoodMoments m = grid.moments(q, t, 1.0);
      INFO("window " << window << " s, frame " << f);
      REQUIRE(m.neighbours == neighbours);
      REQUIRE(m.frames == static_cast<int>(std::count(bits.begin(), bits.end(), true)));
    }
  }
}

TEST_CASE("moment grid: on-surface moments keep the frames' shares that lie on the plane") {
  // Frames 0-3: the plane z = 0.1; frame 4 adds a vertical face x = 0.3 over it (what passes
  // over a road). About q = (0.3, 0.3, 0.1) with the normal z, within 0.1 m the shares holding
  // the face are dropped (its points lie 0.1 - 0.35 m above the plane) and the plane's kept.
  const double cell = 0.5;
  TemporalMomentGrid grid(TemporalMomentGridConfig{1.5, cell});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.02, 0.98);  // inside the block's cells 0 and 1
  for (int f = 0; f < 5; ++f) {
    const double t = kEpoch + 0.1 * f;
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 60; ++i) pts.emplace_back(u(rng), u(rng), 0.1);
    if (f == 4) {
      std::vector<Eigen::Vector3d> face;
      for (int i = 0; i < 40; ++i) face.emplace_back(0.3, u(rng), 0.2 + 0.25 * u(rng));
      pts.insert(pts.end(), face.begin(), face.end());
    }
    grid.insertFrame(t, pts, std::vector<double>(pts.size(), t));
  }
  // Frame 4's shares of the cells at z < 0.5 mix plane and face points: those go whole or stay
  // whole, so at least the 4 x 60 points of frames 0-3 are kept.
  const Eigen::Vector3d q(0.3, 0.3, 0.1);
  const double tq = kEpoch + 0.5;
  const NeighbourhoodMoments all = grid.moments(q, tq, 1.0);
  const NeighbourhoodMoments on = grid.momentsOnSurface(q, tq, 1.0, Eigen::Vector3d::UnitZ(), 0.1);
  CHECK(all.neighbours == 5 * 60 + 40);
  CHECK(all.frames == 5);
  CHECK(on.neighbours < all.neighbours);
  CHECK(on.neighbours >= 4 * 60);
  // What is kept lies on the plane: no spread along z.
  CHECK(on.sum_outer(2, 2) / on.neighbours < 1e-9);
  // A huge tolerance keeps everything, and equals the plain moments.
  checkSame(grid.momentsOnSurface(q, tq, 1.0, Eigen::Vector3d::UnitZ(), 100.0), all, 1e-6);
  // A plane displaced by more than the tolerance is not this surface.
  const NeighbourhoodMoments off = grid.momentsOnSurface(Eigen::Vector3d(0.3, 0.3, 0.35), tq, 1.0,
                                                         Eigen::Vector3d::UnitZ(), 0.1);
  CHECK(off.neighbours == 0);
}
