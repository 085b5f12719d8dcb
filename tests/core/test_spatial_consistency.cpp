// The spatial consistency check, label upsampling and the static-mapping stage that joins them
// with M_scc and the static map. The 4-D test is not run here: its per-point verdict is set by
// hand on the downsampled points, which is what the stage receives from it.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

#include "stlio/core/label_upsampling.hpp"
#include "stlio/core/point_label.hpp"
#include "stlio/core/spatial_consistency.hpp"
#include "stlio/core/static_mapping.hpp"
#include "stlio/core/voxel_downsample.hpp"

using namespace stlio;
using Eigen::Vector3d;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kVoxel = 0.5;  // downsampling edge, the pipeline's default
constexpr double kRate = 10.0;  // scans per second

// ---- Synthetic scenes -------------------------------------------------------------------------
// An 8 x 6 x 3 m room (floor and four walls, no ceiling) sampled afresh every scan at random, so
// no two scans hit the same spots (as with a real scan pattern), plus optionally a 0.5 m box.

enum Surface : int { kFloor, kSouth, kNorth, kWest, kEast, kBox, kSurfaces };

struct Frame {
  std::vector<Vector3d> world;
  std::vector<int> surface;
};

// Uniform points on the rectangle origin + [0,1] u + [0,1] v, jittered +-1 cm along `normal`.
void addRect(Frame& f, int surface, const Vector3d& origin, const Vector3d& u, const Vector3d& v,
             const Vector3d& normal, double density, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), jitter(-0.01, 0.01);
  const int n = static_cast<int>(std::lround(u.norm() * v.norm() * density));
  for (int i = 0; i < n; ++i) {
    f.world.push_back(origin + unit(rng) * u + unit(rng) * v + jitter(rng) * normal);
    f.surface.push_back(surface);
  }
}

void addRoom(Frame& f, std::mt19937& rng, double density = 100.0) {
  const Vector3d X(8, 0, 0), Y(0, 6, 0), Z(0, 0, 3);
  addRect(f, kFloor, Vector3d::Zero(), X, Y, Vector3d::UnitZ(), density, rng);
  addRect(f, kSouth, Vector3d::Zero(), X, Z, Vector3d::UnitY(), density, rng);
  addRect(f, kNorth, Y, X, Z, Vector3d::UnitY(), density, rng);
  addRect(f, kWest, Vector3d::Zero(), Y, Z, Vector3d::UnitX(), density, rng);
  addRect(f, kEast, X, Y, Z, Vector3d::UnitX(), density, rng);
}

// The six faces of a cube of edge `edge` centred at c.
void addBox(Frame& f, const Vector3d& c, double edge, std::mt19937& rng, double density = 800.0) {
  const double h = edge / 2;
  for (int a = 0; a < 3; ++a) {
    Vector3d u = Vector3d::Zero(), v = Vector3d::Zero(), n = Vector3d::Zero();
    u((a + 1) % 3) = edge;
    v((a + 2) % 3) = edge;
    n(a) = 1;
    for (const double side : {-h, h}) {
      Vector3d origin = c - Vector3d::Constant(h);
      origin(a) = c(a) + side;
      addRect(f, kBox, origin, u, v, n, density, rng);
    }
  }
}

void shuffle(Frame& f, std::mt19937& rng) {
  std::vector<size_t> order(f.world.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  Frame out;
  for (size_t i : order) {
    out.world.push_back(f.world[i]);
    out.surface.push_back(f.surface[i]);
  }
  f = std::move(out);
}

// The sensor drifts and turns slowly through the room, so the body-frame downsampling grid lies
// differently on the world every scan.
Eigen::Isometry3d poseAt(int scan) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vector3d(3.0 + 0.02 * scan, 1.5, 1.5);
  T.linear() = Eigen::AngleAxisd(0.03 * scan, Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// The 4-D test's verdict for a kept point, from the surface it lies on and where (world).
using Rule = std::function<Stability(int surface, const Vector3d& world)>;

struct Processed {
  StaticMappingOutput out;
  // labels counted per surface: [surface][label]
  std::array<std::array<int, 4>, kSurfaces> count{};
  int of(int surface) const {
    int n = 0;
    for (int c : count[static_cast<size_t>(surface)]) n += c;
    return n;
  }
  int label(int surface, uint8_t l) const { return count[static_cast<size_t>(surface)][l]; }
  int anywhere(uint8_t l) const {
    int n = 0;
    for (const auto& c : count) n += c[l];
    return n;
  }
};

// One scan through the stage: body points from the world ones, downsampled in the body frame,
// the 4-D test's verdict per kept point from `rule` on the surface the kept point lies on.
Processed processScan(StaticMapping& mapping, int scan, const Frame& f, const Rule& rule) {
  const Eigen::Isometry3d pose = poseAt(scan);
  std::vector<Vector3d> body(f.world.size());
  for (size_t i = 0; i < body.size(); ++i) body[i] = pose.inverse() * f.world[i];
  const Downsampled ds = voxelDownsample(body, kVoxel);
  std::vector<Stability> stability(ds.kept.size());
  for (size_t k = 0; k < ds.kept.size(); ++k)
    stability[k] = rule(f.surface[ds.kept[k]], f.world[ds.kept[k]]);
  Processed p;
  p.out = mapping.process(scan / kRate, pose, body, ds, kVoxel, &stability);
  REQUIRE(p.out.labels.size() == f.world.size());
  for (size_t i = 0; i < f.world.size(); ++i)
    ++p.count[static_cast<size_t>(f.surface[i])][p.out.labels[i]];
  return p;
}

Frame roomFrame(std::mt19937& rng) {
  Frame f;
  addRoom(f, rng);
  shuffle(f, rng);
  return f;
}

const Rule kAllStable = [](int, const Vector3d&) { return Stability::kStable; };

// Surfaces `flagged` get `flag`, the others are stable.
Rule flagSurfaces(std::vector<int> flagged, Stability flag) {
  return [flagged, flag](int s, const Vector3d&) {
    return std::count(flagged.begin(), flagged.end(), s) ? flag : Stability::kStable;
  };
}

}  // namespace

// ---- The stage on whole scenes ----------------------------------------------------------------

TEST_CASE(
    "spatial consistency: two static scans of a newly entered room produce no DYNAMIC points") {
  // The sensor enters the room: for the first second (10 scans) the 4-D test sees the floor and
  // walls as stable, and M_scc learns them (each 0.2 m voxel gets points from >= 5 scans). Then
  // the scan pattern changes (the sensor turns, a new part of the room fills the window) and in
  // two scans the 4-D test flags whole walls as unstable: false positives. Each wall is one
  // compact, plane-shaped cluster, so it passes the shape tests and is judged on M_scc: its
  // voxels are static there, so it returns to STATIC, and nothing in the room is DYNAMIC.
  std::mt19937 rng(21);
  StaticMapping mapping;
  for (int s = 0; s < 10; ++s) {
    const Processed p = processScan(mapping, s, roomFrame(rng), kAllStable);
    CHECK(p.anywhere(kDynamic) == 0);
    CHECK(p.anywhere(kStatic) == static_cast<int>(p.out.labels.size()));
  }
  // The transform is applied: M_scc is in the world frame.
  CHECK(mapping.shortTerm().isStatic(Vector3d(4.05, 3.05, 0.0)));
  CHECK(mapping.shortTerm().isStatic(Vector3d(4.05, 0.0, 1.55)));

  const std::array<Rule, 2> flagged{flagSurfaces({kSouth, kNorth}, Stability::kUnstable),
                                    flagSurfaces({kWest, kEast}, Stability::kUnstable)};
  for (int k = 0; k < 2; ++k) {
    const Processed p =
        processScan(mapping, 10 + k, roomFrame(rng), flagged[static_cast<size_t>(k)]);
    INFO("scan " << 10 + k);
    CHECK(p.anywhere(kDynamic) == 0);
    CHECK(p.out.counts.clusters == 2);  // one per flagged wall
    CHECK(p.out.counts.false_positive == 2);
    CHECK(p.out.counts.dynamic == 0);
    // Back to STATIC, not merely held back as UNRELIABLE.
    CHECK(p.anywhere(kStatic) == static_cast<int>(p.out.labels.size()));
  }
}

TEST_CASE(
    "spatial consistency: with M_scc still empty an unstable surface is DYNAMIC, an unreliable one "
    "UNRELIABLE") {
  // What happens on the very first scans of a room: with M_scc empty (no scan of the room yet,
  // or fewer than min_scans) a compact unstable patch has no static voxels to be compared with,
  // so a surface the 4-D test flags unstable there comes out DYNAMIC: the check only corrects
  // surfaces seen static for min_scans scans within the lifetime. In the pipeline the 4-D test
  // reports a surface it has too little history of as kUnreliable rather than kUnstable, and
  // that stays UNRELIABLE.
  std::mt19937 rng(22);
  StaticMapping fresh;
  const Processed unstable =
      processScan(fresh, 0, roomFrame(rng), flagSurfaces({kSouth, kNorth}, Stability::kUnstable));
  CHECK(unstable.out.counts.dynamic == 2);
  CHECK(unstable.label(kSouth, kDynamic) > 0.9 * unstable.of(kSouth));
  CHECK(unstable.label(kNorth, kDynamic) > 0.9 * unstable.of(kNorth));
  CHECK(unstable.label(kFloor, kDynamic) < 0.05 * unstable.of(kFloor));
  StaticMapping fresh2;
  const Processed unreliable = processScan(fresh2, 0, roomFrame(rng),
                                           flagSurfaces({kSouth, kNorth}, Stability::kUnreliable));
  CHECK(unreliable.anywhere(kDynamic) == 0);
  CHECK(unreliable.out.counts.clusters == 0);
  CHECK(unreliable.label(kSouth, kUnreliable) > 0.9 * unreliable.of(kSouth));
}

TEST_CASE(
    "spatial consistency: a box moving through a static room is DYNAMIC in every scan after the "
    "window fills") {
  // A 0.5 m box crosses the room at 1 m/s for 4 s (twice M_scc's lifetime), carried 0.7 m above
  // the floor so that no 0.5 m downsampling voxel holds both box and room points (all points of
  // a voxel take one kept point's label: the floor right under an object would share it, a
  // matter of resolution and not of this test). The room is stable every scan. The 4-D test
  // misses the box in its first two scans (its window has not seen it move yet), so those box
  // points are STATIC and go into M_scc; from then on it flags the box unstable. The box must be
  // DYNAMIC from that third scan on, so in particular in every scan after M_scc's own warm-up
  // (min_scans scans), and the room never.
  const auto run = [](const StaticMappingConfig& config,
                      const std::function<void(int, const Processed&)>& check) {
    std::mt19937 rng(23);
    StaticMapping mapping(config);
    StaticMapReplica replica;
    for (int s = 0; s < 40; ++s) {
      Frame f;
      addRoom(f, rng);
      addBox(f, Vector3d(1.5 + 1.0 * s / kRate, 3.0, 0.95), 0.5, rng);
      shuffle(f, rng);
      const bool missed = s < 2;
      const Processed p = processScan(mapping, s, f, [missed](int surface, const Vector3d&) {
        return surface == kBox && !missed ? Stability::kUnstable : Stability::kStable;
      });
      INFO("scan " << s);
      check(s, p);
      replica.apply(p.out.delta);  // the DYNAMIC box clears regions: the replica follows
    }
    CHECK(replica.snapshot().points == mapping.map().snapshot().points);
  };
  SECTION("M_scc wants points from min_scans scans: the box's two missed scans do not count") {
    run(StaticMappingConfig{}, [](int s, const Processed& p) {
      CHECK(p.anywhere(kDynamic) == p.label(kBox, kDynamic));  // the room is never DYNAMIC
      if (s < 2) return;
      CHECK(p.label(kBox, kDynamic) >= 0.95 * p.of(kBox));
      CHECK(p.out.counts.dynamic == 1);
      CHECK(p.out.counts.false_positive == 0);
    });
  }
  SECTION("contrast: with a voxel static on first touch the box is taken for a false positive") {
    // The authors' M_scc rule (one static point makes a voxel static): the two missed scans
    // make the box's voxels static, so the box returns to STATIC, goes into M_scc again, and
    // stays STATIC for the whole crossing. This is what min_points / min_scans prevent.
    StaticMappingConfig first_touch;
    first_touch.consistency.short_term.min_points = 1;
    first_touch.consistency.short_term.min_scans = 1;
    run(first_touch, [](int s, const Processed& p) {
      CHECK(p.anywhere(kDynamic) == 0);
      if (s >= 2) CHECK(p.out.counts.false_positive == 1);
    });
  }
}

TEST_CASE("spatial consistency: an isolated unstable point is UNRELIABLE, not DYNAMIC") {
  std::mt19937 rng(24);
  StaticMapping mapping;
  for (int s = 0; s < 10; ++s) processScan(mapping, s, roomFrame(rng), kAllStable);
  for (const int flagged : {1, 2}) {  // fewer than DBSCAN's min_points (3) together
    INFO(flagged << " unstable kept points");
    int taken = 0;
    const Processed p = processScan(
        mapping, 10 + flagged, roomFrame(rng), [&taken, flagged](int s, const Vector3d& w) {
          if (s != kFloor || taken >= flagged || (w - Vector3d(4, 3, 0)).norm() > 0.6)
            return Stability::kStable;
          ++taken;
          return Stability::kUnstable;
        });
    REQUIRE(taken == flagged);
    CHECK(p.anywhere(kDynamic) == 0);
    CHECK(p.out.counts.clusters == 0);
    CHECK(p.out.counts.noise_points > 0);
    CHECK(p.anywhere(kUnreliable) == p.out.counts.noise_points);
  }
}

// ---- spatialConsistencyCheck on hand-made clouds ------------------------------------------

namespace {

// A cloud downsampled at kVoxel, each raw point labelled by its own voxel's kept point (no
// upsampling), the verdict per kept point from `rule` on its position.
struct Cloud {
  std::vector<Vector3d> raw, ds_world;
  std::vector<int32_t> source;
  std::vector<Stability> stability;
};

Cloud cloudOf(const std::vector<Vector3d>& raw,
              const std::function<Stability(const Vector3d&)>& rule) {
  Cloud c;
  c.raw = raw;
  const Downsampled ds = voxelDownsample(raw, kVoxel);
  c.source = ds.represented_by;
  for (uint32_t k : ds.kept) {
    c.ds_world.push_back(raw[k]);
    c.stability.push_back(rule(raw[k]));
  }
  return c;
}

SpatialConsistencyResult check(const Cloud& c, const ShortTermStaticMap& scc,
                               const SpatialConsistencyConfig& config = {}) {
  return spatialConsistencyCheck(c.raw, c.source, c.ds_world, c.stability, scc, config);
}

// Points on a grid of `step` filling the box [lo, hi], both ends included (hi - lo a multiple of
// step).
std::vector<Vector3d> grid(const Vector3d& lo, const Vector3d& hi, double step) {
  std::vector<Vector3d> out;
  const Eigen::Array3i n = ((hi - lo) / step).array().round().cast<int>() + 1;
  for (int i = 0; i < n(0); ++i)
    for (int j = 0; j < n(1); ++j)
      for (int k = 0; k < n(2); ++k) out.push_back(lo + step * Vector3d(i, j, k));
  return out;
}

std::vector<Vector3d> join(std::vector<Vector3d> a, const std::vector<Vector3d>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const auto kUnstableAll = [](const Vector3d&) { return Stability::kUnstable; };

int countLabel(const SpatialConsistencyResult& r, uint8_t l) {
  return static_cast<int>(std::count(r.labels.begin(), r.labels.end(), l));
}

}  // namespace

TEST_CASE("spatial consistency: a compact unstable cluster unknown to M_scc is DYNAMIC") {
  const ShortTermStaticMap empty;
  const Cloud c = cloudOf(grid(Vector3d(1, 1, 0.2), Vector3d(1.8, 1.8, 1.0), 0.1), kUnstableAll);
  const SpatialConsistencyResult r = check(c, empty);
  REQUIRE(r.clusters.size() == 1);
  CHECK(r.clusters[0].verdict == ClusterVerdict::kDynamic);
  CHECK(r.clusters[0].raw_points == static_cast<int>(c.raw.size()));
  CHECK(r.clusters[0].static_share == 0.0);
  CHECK((r.clusters[0].min - Vector3d(1, 1, 0.2)).norm() < 1e-9);
  CHECK((r.clusters[0].max - Vector3d(1.8, 1.8, 1.0)).norm() < 1e-9);
  CHECK(countLabel(r, kDynamic) == static_cast<int>(c.raw.size()));
  CHECK(r.noise_points == 0);

  SECTION("the same cluster over voxels M_scc holds static is a false positive: STATIC") {
    ShortTermStaticMap scc;
    for (int s = 0; s < 5; ++s) scc.update(0.1 * s, Vector3d::Zero(), c.raw);
    const SpatialConsistencyResult fp = check(c, scc);
    REQUIRE(fp.clusters.size() == 1);
    CHECK(fp.clusters[0].verdict == ClusterVerdict::kFalsePositive);
    CHECK(fp.clusters[0].static_share == 1.0);
    CHECK(countLabel(fp, kStatic) == static_cast<int>(c.raw.size()));
  }
  SECTION("with the check disabled unstable points are DYNAMIC as they are") {
    SpatialConsistencyConfig off;
    off.enabled = false;
    const Cloud lone = cloudOf({Vector3d(5, 5, 5)}, kUnstableAll);
    const SpatialConsistencyResult r2 = check(lone, empty, off);
    CHECK(r2.labels == std::vector<uint8_t>{kDynamic});
    CHECK(r2.clusters.empty());
  }
}

TEST_CASE("spatial consistency: a confirmed object takes in its UNRELIABLE neighbours") {
  // A moving box (unstable), its front seen for the first time (no history: UNRELIABLE) 0.2 m
  // ahead of it, and an unrelated unreliable patch 3 m away.
  const std::vector<Vector3d> box = grid(Vector3d(1, 1, 0.2), Vector3d(1.8, 1.8, 1.0), 0.1);
  const std::vector<Vector3d> front = grid(Vector3d(2.0, 1, 0.2), Vector3d(2.2, 1.8, 1.0), 0.1);
  const std::vector<Vector3d> far = grid(Vector3d(5, 1, 0.2), Vector3d(5.4, 1.8, 1.0), 0.1);
  const Cloud c = cloudOf(join(join(box, front), far), [](const Vector3d& p) {
    return p.x() < 1.9 ? Stability::kUnstable : Stability::kUnreliable;
  });
  const auto labelsOf = [&](const SpatialConsistencyResult& r, size_t from, size_t n) {
    return std::vector<uint8_t>(r.labels.begin() + long(from), r.labels.begin() + long(from + n));
  };
  const ShortTermStaticMap empty;
  SpatialConsistencyConfig config;
  config.grow_distance = 0.5;
  const SpatialConsistencyResult r = check(c, empty, config);
  REQUIRE(r.clusters.size() == 1);
  CHECK(r.clusters[0].verdict == ClusterVerdict::kDynamic);
  CHECK(labelsOf(r, 0, box.size()) == std::vector<uint8_t>(box.size(), kDynamic));
  CHECK(labelsOf(r, box.size(), front.size()) == std::vector<uint8_t>(front.size(), kDynamic));
  CHECK(labelsOf(r, box.size() + front.size(), far.size()) ==
        std::vector<uint8_t>(far.size(), kUnreliable));
  CHECK(r.grown_points == static_cast<int>(front.size()));

  SECTION("not where M_scc holds the neighbours static") {
    ShortTermStaticMap scc;
    for (int s = 0; s < 5; ++s) scc.update(0.1 * s, Vector3d::Zero(), front);
    const SpatialConsistencyResult k = check(c, scc, config);
    CHECK(labelsOf(k, box.size(), front.size()) ==
          std::vector<uint8_t>(front.size(), kUnreliable));
    CHECK(k.grown_points == 0);
  }
  SECTION("off (0), or a negative value left unresolved, grows nothing") {
    for (double off : {0.0, -1.0}) {
      config.grow_distance = off;
      const SpatialConsistencyResult k = check(c, empty, config);
      CHECK(labelsOf(k, box.size(), front.size()) ==
            std::vector<uint8_t>(front.size(), kUnreliable));
    }
  }
}

TEST_CASE(
    "spatial consistency: an isolated unstable downsampled point labels its raw points "
    "UNRELIABLE") {
  // A stable floor, one of its kept points unstable: all raw points it labels become UNRELIABLE
  // and are counted as noise; the rest stay STATIC.
  const std::vector<Vector3d> floor = grid(Vector3d(0, 0, 0.01), Vector3d(4, 4, 0.01), 0.1);
  const Cloud c = cloudOf(floor, [](const Vector3d& p) {  // the kept point of voxel (4, 4, 0)
    return p.x() >= 2 && p.x() < 2.5 && p.y() >= 2 && p.y() < 2.5 ? Stability::kUnstable
                                                                  : Stability::kStable;
  });
  REQUIRE(std::count(c.stability.begin(), c.stability.end(), Stability::kUnstable) == 1);
  const SpatialConsistencyResult r = check(c, ShortTermStaticMap{});
  int in_voxel = 0;
  for (size_t i = 0; i < c.raw.size(); ++i) {
    const bool mine = c.stability[static_cast<size_t>(c.source[i])] == Stability::kUnstable;
    in_voxel += mine;
    CHECK(r.labels[i] == (mine ? kUnreliable : kStatic));
  }
  CHECK(in_voxel == 25);  // the 5 x 5 grid points of that 0.5 m voxel
  CHECK(r.noise_points == in_voxel);
  CHECK(r.clusters.empty());
}

TEST_CASE("spatial consistency: an oversized or elongated cluster is rejected, UNRELIABLE") {
  const ShortTermStaticMap empty;
  SECTION("box volume above max_box_volume: a floor and a wall, 10 x 10 x 5 m (500 m^3)") {
    const Cloud c = cloudOf(join(grid(Vector3d(0, 0, 0), Vector3d(10, 10, 0), 0.2),
                                 grid(Vector3d(0, 0, 0.1), Vector3d(10, 0, 5), 0.2)),
                            kUnstableAll);
    const SpatialConsistencyResult r = check(c, empty);
    REQUIRE(r.clusters.size() == 1);
    CHECK(r.clusters[0].verdict == ClusterVerdict::kTooLarge);
    CHECK(countLabel(r, kUnreliable) == static_cast<int>(c.raw.size()));
    // Rejected on shape before M_scc is asked: static there, still not STATIC.
    ShortTermStaticMap scc;
    for (int s = 0; s < 5; ++s) scc.update(0.1 * s, Vector3d::Zero(), c.raw);
    const SpatialConsistencyResult known = check(c, scc);
    REQUIRE(known.clusters.size() == 1);
    CHECK(known.clusters[0].verdict == ClusterVerdict::kTooLarge);
    CHECK(known.clusters[0].static_share > 0.99);
    CHECK(countLabel(known, kUnreliable) == static_cast<int>(c.raw.size()));
  }
  SECTION("longest edge over the middle one above max_elongation: an 8 m long, 0.6 m high strip") {
    const Cloud c = cloudOf(grid(Vector3d(0, 0, 0.2), Vector3d(8, 0, 0.8), 0.05), kUnstableAll);
    const SpatialConsistencyResult r = check(c, empty);
    REQUIRE(r.clusters.size() == 1);
    CHECK(r.clusters[0].verdict == ClusterVerdict::kElongated);  // 8 / 0.6, volume 0.005 m^3
    CHECK(countLabel(r, kUnreliable) == static_cast<int>(c.raw.size()));
    SpatialConsistencyConfig lenient;
    lenient.max_elongation = 15;
    CHECK(check(c, empty, lenient).clusters[0].verdict == ClusterVerdict::kDynamic);
  }
  SECTION("more raw points than max_cluster_points") {
    const Cloud c = cloudOf(grid(Vector3d(1, 1, 1), Vector3d(1.9, 1.9, 1.9), 0.1), kUnstableAll);
    SpatialConsistencyConfig config;
    config.max_cluster_points = 999;
    REQUIRE(c.raw.size() == 1000);
    CHECK(check(c, empty, config).clusters[0].verdict == ClusterVerdict::kTooLarge);
    config.max_cluster_points = 1000;
    CHECK(check(c, empty, config).clusters[0].verdict == ClusterVerdict::kDynamic);
  }
}

TEST_CASE(
    "spatial consistency: a cluster of fewer raw points than min_cluster_points is UNRELIABLE") {
  const ShortTermStaticMap empty;
  // Four points in four 0.5 m voxels, within DBSCAN's eps of each other: a cluster of 4 raw points.
  std::vector<Vector3d> raw{{0.1, 0.1, 0.1}, {0.6, 0.1, 0.1}, {0.1, 0.6, 0.1}, {0.1, 0.1, 0.6}};
  const SpatialConsistencyResult small = check(cloudOf(raw, kUnstableAll), empty);
  REQUIRE(small.clusters.size() == 1);
  CHECK(small.clusters[0].raw_points == 4);
  CHECK(small.clusters[0].verdict == ClusterVerdict::kTooSmall);
  CHECK(small.labels == std::vector<uint8_t>(4, kUnreliable));
  CHECK(small.noise_points == 0);          // a cluster, just too small: not noise
  raw.push_back(Vector3d(0.3, 0.3, 0.3));  // a fifth raw point in the first voxel
  const SpatialConsistencyResult five = check(cloudOf(raw, kUnstableAll), empty);
  REQUIRE(five.clusters.size() == 1);
  CHECK(five.clusters[0].raw_points == 5);
  CHECK(five.clusters[0].verdict == ClusterVerdict::kDynamic);
  CHECK(five.labels == std::vector<uint8_t>(5, kDynamic));
}

TEST_CASE(
    "spatial consistency: points without a downsampled point are FILTERED; sizes must agree") {
  const Cloud c = cloudOf(grid(Vector3d(0, 0, 0), Vector3d(1, 1, 0.5), 0.1), kUnstableAll);
  std::vector<int32_t> source = c.source;
  source[3] = -1;
  const SpatialConsistencyResult r =
      spatialConsistencyCheck(c.raw, source, c.ds_world, c.stability, ShortTermStaticMap{}, {});
  CHECK(r.labels[3] == kFiltered);
  CHECK(countLabel(r, kFiltered) == 1);
  std::vector<int32_t> short_source(c.source.begin(), c.source.end() - 1);
  CHECK_THROWS_AS(spatialConsistencyCheck(c.raw, short_source, c.ds_world, c.stability,
                                          ShortTermStaticMap{}, {}),
                  std::invalid_argument);
  std::vector<Stability> short_stability(c.stability.begin(), c.stability.end() - 1);
  CHECK_THROWS_AS(spatialConsistencyCheck(c.raw, c.source, c.ds_world, short_stability,
                                          ShortTermStaticMap{}, {}),
                  std::invalid_argument);
}

// The downsampler gives non-finite points no representative, but direct callers may pass one
// with a source: it must not join a cluster (its NaN would poison the box and every shape test).
TEST_CASE("spatial consistency: a non-finite raw point is FILTERED even with a source") {
  Cloud c = cloudOf(join(grid(Vector3d(0, 0, 0), Vector3d(10, 10, 0), 0.2),
                         grid(Vector3d(0, 0, 0.1), Vector3d(10, 0, 5), 0.2)),
                    kUnstableAll);
  c.raw.insert(c.raw.begin(), Vector3d(kNaN, 0, 0));
  c.source.insert(c.source.begin(), 0);
  const SpatialConsistencyResult r = check(c, ShortTermStaticMap{});
  CHECK(r.labels[0] == kFiltered);
  REQUIRE(r.clusters.size() == 1);
  CHECK(r.clusters[0].raw_points == static_cast<int>(c.raw.size()) - 1);
  CHECK(r.clusters[0].verdict == ClusterVerdict::kTooLarge);
  CHECK(countLabel(r, kDynamic) == 0);
}

TEST_CASE(
    "static mapping: points outside the downsampled set are FILTERED; without stability every kept "
    "point is STATIC") {
  std::mt19937 rng(25);
  StaticMapping mapping;
  for (int s = 0; s < 6; ++s) {
    const Frame f = roomFrame(rng);
    const Eigen::Isometry3d pose = poseAt(s);
    std::vector<Vector3d> body(f.world.size());
    for (size_t i = 0; i < body.size(); ++i) body[i] = pose.inverse() * f.world[i];
    body[10] = Vector3d(kNaN, 0, 0);
    std::vector<uint8_t> mask(body.size(), 1);
    for (size_t i = 0; i < mask.size(); i += 5) mask[i] = 0;  // e.g. too close, self-hits
    const Downsampled ds = voxelDownsample(body, kVoxel, &mask);
    const bool detection = s % 2 == 1;  // alternate: no detection / a 4-D verdict
    std::vector<Stability> stability(ds.kept.size(), Stability::kStable);
    for (size_t k = 0; k < stability.size(); k += 7) stability[k] = Stability::kUnstable;
    const StaticMappingOutput out =
        mapping.process(s / kRate, pose, body, ds, kVoxel, detection ? &stability : nullptr);
    REQUIRE(out.labels.size() == body.size());
    INFO("scan " << s << (detection ? " with" : " without") << " stability");
    CHECK(out.labels[10] == kFiltered);
    CHECK(out.labels[0] == kFiltered);
    for (size_t i = 0; i < body.size(); ++i) {
      if (ds.represented_by[i] < 0)
        CHECK(out.labels[i] == kFiltered);
      else if (!detection)
        CHECK(out.labels[i] == kStatic);
      else
        CHECK(out.labels[i] != kFiltered);
    }
    CHECK(out.delta.version == static_cast<uint64_t>(s + 1));
    if (s == 0) CHECK(out.delta.added.size() > 1000);  // the STATIC points fed the map
    CHECK(out.counts.map_points == mapping.map().size());
  }
  CHECK(mapping.shortTerm().staticVoxelCount() > 1000);  // ... and M_scc
}

// ---- Label upsampling ---------------------------------------------------------------------

TEST_CASE("label upsampling: near unstable points a raw point takes the nearest representative") {
  // 1 m voxels along x. Voxel 0 (unstable) holds points only near its +x face, so its kept
  // point is at x = 0.9; voxel 1 (stable) keeps x = 1.5. Voxels 5 and 6 are stable, far from any
  // unstable voxel; voxel 6 keeps x = 6.05, near its -x face.
  const double v = 1.0;
  const std::vector<Vector3d> pts{
      {0.9, 0.5, 0.5},   // 0: kept, voxel 0, unstable
      {1.5, 0.5, 0.5},   // 1: kept, voxel 1, stable
      {1.1, 0.5, 0.5},   // 2: voxel 1, 0.2 from voxel 0's kept point: takes it
      {1.9, 0.5, 0.5},   // 3: voxel 1, nearest its own
      {0.95, 0.5, 0.5},  // 4: voxel 0, nearest its own
      {5.5, 0.5, 0.5},   // 5: kept, voxel 5, stable
      {6.05, 0.5, 0.5},  // 6: kept, voxel 6, stable
      {5.95, 0.5, 0.5},  // 7: voxel 5, 0.1 from voxel 6's point, 0.45 from its own: no unstable
                         //    voxel near, so no search: its own
      {9, 9, 9},         // 8: masked out of the downsampling
  };
  std::vector<uint8_t> mask(pts.size(), 1);
  mask[8] = 0;
  const Downsampled ds = voxelDownsample(pts, v, &mask);
  REQUIRE(ds.kept == std::vector<uint32_t>{0, 1, 5, 6});
  const uint8_t stable = static_cast<uint8_t>(Stability::kStable);
  const uint8_t unstable = static_cast<uint8_t>(Stability::kUnstable);
  const std::vector<uint8_t> classes{unstable, stable, stable, stable};
  const std::vector<int32_t> r = nearestRepresentatives(pts, ds, v, classes, unstable);
  CHECK(r == std::vector<int32_t>{0, 1, 0, 1, 0, 2, 3, 2, -1});
  CHECK(ds.represented_by == std::vector<int32_t>{0, 1, 1, 1, 0, 2, 3, 2, -1});

  SECTION("a point of an unstable voxel nearer a stable neighbour's point takes that one") {
    // Voxel (0, 1, 0), stable, keeps (0.5, 1.05, 0.5), just across the face from (0.5, 0.95,
    // 0.5) in voxel 0, whose own kept point (0.9, 0.5, 0.5) is 0.6 away.
    std::vector<Vector3d> p2(pts);
    p2.push_back(Vector3d(0.5, 1.05, 0.5));  // 9: kept 4
    p2.push_back(Vector3d(0.5, 0.95, 0.5));  // 10: voxel 0
    std::vector<uint8_t> m2(mask);
    m2.resize(p2.size(), 1);
    const Downsampled d2 = voxelDownsample(p2, v, &m2);
    REQUIRE(d2.kept == std::vector<uint32_t>{0, 1, 5, 6, 9});
    REQUIRE(d2.represented_by[10] == 0);
    const std::vector<int32_t> r2 =
        nearestRepresentatives(p2, d2, v, {unstable, stable, stable, stable, stable}, unstable);
    CHECK(r2 == std::vector<int32_t>{0, 1, 0, 1, 0, 2, 3, 2, -1, 4, 4});
  }
  SECTION("with every class the same no point changes hands") {
    const std::vector<int32_t> all_stable =
        nearestRepresentatives(pts, ds, v, std::vector<uint8_t>(4, stable), unstable);
    CHECK(all_stable == ds.represented_by);
    const std::vector<int32_t> all_unstable =
        nearestRepresentatives(pts, ds, v, std::vector<uint8_t>(4, unstable), unstable);
    CHECK(all_unstable == ds.represented_by);
  }
  SECTION("a tie goes to the lower kept index") {
    // Voxel 0 keeps x = 0.75, voxel 1 keeps x = 1.25; the point at x = 1.0 is 0.25 from both.
    const std::vector<Vector3d> t{{0.75, 0.5, 0.5}, {1.25, 0.5, 0.5}, {1.0, 0.5, 0.5}};
    const Downsampled dt = voxelDownsample(t, v);
    REQUIRE(dt.kept == std::vector<uint32_t>{0, 1});
    CHECK(nearestRepresentatives(t, dt, v, {unstable, stable}, unstable)[2] == 0);
    CHECK(nearestRepresentatives(t, dt, v, {stable, unstable}, unstable)[2] == 0);
  }
  SECTION("sizes that do not match the downsampling are rejected") {
    CHECK_THROWS_AS(nearestRepresentatives(pts, ds, v, {stable}, unstable), std::invalid_argument);
    const std::vector<Vector3d> fewer(pts.begin(), pts.end() - 1);
    CHECK_THROWS_AS(nearestRepresentatives(fewer, ds, v, classes, unstable), std::invalid_argument);
  }
}
