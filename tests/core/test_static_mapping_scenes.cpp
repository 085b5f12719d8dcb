// The static-mapping stage that joins the spatial consistency check and label upsampling with
// M_scc and the static map, run on synthetic scenes. The 4-D test is not run here: its per-point
// verdict is set by hand on the downsampled points, which is what the stage receives from it.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "stlio/core/point_label.hpp"
#include "stlio/core/static_mapping.hpp"
#include "stlio/core/voxel_downsample.hpp"

#include "static_mapping_test_helpers.hpp"

using namespace stlio;
using namespace stlio::static_mapping_test;
using Eigen::Vector3d;

namespace {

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
    // Its parts' times are measured (wall clock: only that each took some time).
    CHECK(p.out.times.labels > 0);
    CHECK(p.out.times.scc_map > 0);
    CHECK(p.out.times.static_map > 0);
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
