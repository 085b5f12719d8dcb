#include "stlio/sim/scene_generators.hpp"

#include <cmath>
#include <stdexcept>

#include "stlio/sim/random.hpp"

namespace stlio::sim {
namespace {

// Sequential draws from a counter-based stream, so that every generator is deterministic.
class Draw {
 public:
  Draw(uint64_t seed, uint64_t stream) : rng_(seed, stream) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * rng_.uniform(next_++); }

 private:
  CounterRng rng_;
  uint64_t next_ = 0;
};

StaticPrimitive box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw,
                    float reflectivity) {
  StaticPrimitive p;
  p.kind = StaticPrimitive::Kind::kBox;
  p.box.center = centre;
  p.box.half_size = 0.5 * size;
  p.box.yaw = yaw;
  p.reflectivity = reflectivity;
  return p;
}

StaticPrimitive cylinder(const Eigen::Vector2d& centre, double radius, double z0, double z1,
                         float reflectivity) {
  StaticPrimitive p;
  p.kind = StaticPrimitive::Kind::kCylinder;
  p.cylinder.center = centre;
  p.cylinder.radius = radius;
  p.cylinder.z_min = z0;
  p.cylinder.z_max = z1;
  p.reflectivity = reflectivity;
  return p;
}

}  // namespace

void generateStreet(const StreetSpec& s, uint64_t seed, std::vector<StaticPrimitive>* out) {
  Draw draw(seed, kStreamScene * 100 + 1);
  for (int side : {-1, 1}) {
    // Buildings: varied frontage, depth, height and setback, gaps, side streets.
    double x = s.start.x();
    double next_cross = s.start.x() + s.cross_street_every;
    while (x < s.start.x() + s.length) {
      if (s.cross_street_every > 0 && x > next_cross) {
        x += 12;  // side street
        next_cross += s.cross_street_every;
        continue;
      }
      const double frontage = draw.uniform(8, 25), depth = draw.uniform(8, 15);
      const double height = draw.uniform(5, 22), setback = draw.uniform(0, 2.5);
      const double y = s.start.y() + side * (s.half_width + s.sidewalk + setback + depth / 2);
      out->push_back(box({x + frontage / 2, y, height / 2}, {frontage, depth, height},
                         draw.uniform(-0.03, 0.03), static_cast<float>(draw.uniform(0.3, 0.7))));
      // Balconies / shop signs break up the facades.
      if (draw.uniform(0, 1) < 0.5) {
        const double yf = y - side * (depth / 2 + 0.4);
        out->push_back(box({x + frontage / 2, yf, draw.uniform(2.5, 4)},
                           {frontage * draw.uniform(0.3, 0.8), 0.8, 0.3}, 0, 0.6f));
      }
      x += frontage + draw.uniform(0, 5);
    }
    const double kerb = s.start.y() + side * s.half_width;
    if (s.pole_spacing > 0) {
      for (double px = s.start.x() + draw.uniform(0, s.pole_spacing); px < s.start.x() + s.length;
           px += s.pole_spacing * draw.uniform(0.8, 1.2)) {
        out->push_back(cylinder({px, kerb + side * 0.5}, 0.12, 0, 6, 0.7f));
      }
    }
    if (s.tree_spacing > 0) {
      for (double tx = s.start.x() + draw.uniform(0, s.tree_spacing); tx < s.start.x() + s.length;
           tx += s.tree_spacing * draw.uniform(0.7, 1.3)) {
        const double ty = kerb + side * (s.sidewalk - 0.8);
        out->push_back(cylinder({tx, ty}, 0.2, 0, 2.6, 0.4f));
        out->push_back(box({tx, ty, 3.6}, Eigen::Vector3d::Constant(draw.uniform(2, 3)),
                           draw.uniform(0, M_PI), 0.3f));
      }
    }
    // Parked cars along the kerb, and a low wall / bench now and then.
    for (double cx = s.start.x(); cx < s.start.x() + s.length; cx += 6) {
      const double r = draw.uniform(0, 1);
      if (r < s.parked_car_share) {
        out->push_back(box({cx + 3, kerb - side * 1.1, 0.75}, {4.4, 1.8, 1.5},
                           draw.uniform(-0.05, 0.05), 0.6f));
      } else if (r > 0.92) {
        out->push_back(box({cx + 3, kerb + side * 1.8, 0.25}, {2.0, 0.5, 0.5}, 0, 0.5f));
      }
    }
  }
}

void generateTunnel(const TunnelSpec& s, std::vector<StaticPrimitive>* out) {
  const double cx = s.start.x() + s.length / 2;
  for (int side : {-1, 1}) {
    const double y = s.start.y() + side * (s.width / 2 + s.wall_thickness / 2);
    out->push_back(box({cx, y, s.height / 2}, {s.length, s.wall_thickness, s.height}, 0, 0.4f));
    if (s.feature_spacing > 0) {
      for (double x = s.start.x() + s.feature_spacing; x < s.start.x() + s.length;
           x += s.feature_spacing) {
        out->push_back(box({x, y - side * (s.wall_thickness / 2 + 0.1), s.height * 0.7},
                           {0.4, 0.2, 0.4}, 0, 0.8f));
      }
    }
  }
  out->push_back(box({cx, s.start.y(), s.height + s.wall_thickness / 2},
                     {s.length, s.width + 2 * s.wall_thickness, s.wall_thickness}, 0, 0.4f));
}

void generateScatter(const ScatterSpec& s, uint64_t seed, std::vector<StaticPrimitive>* out) {
  Draw draw(seed, kStreamScene * 100 + 2);
  auto place = [&](Eigen::Vector2d* p) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      *p = {draw.uniform(s.min.x(), s.max.x()), draw.uniform(s.min.y(), s.max.y())};
      const bool clear = (p->array() < s.keep_clear_min.array()).any() ||
                         (p->array() > s.keep_clear_max.array()).any();
      if (clear) return true;
    }
    return false;
  };
  Eigen::Vector2d p;
  for (int i = 0; i < s.poles; ++i)
    if (place(&p))
      out->push_back(cylinder(p, draw.uniform(0.08, 0.3), 0, draw.uniform(2, 8), 0.6f));
  for (int i = 0; i < s.boxes; ++i) {
    if (!place(&p)) continue;
    const Eigen::Vector3d size(draw.uniform(1, 4), draw.uniform(1, 4), draw.uniform(0.5, 3));
    out->push_back(box({p.x(), p.y(), size.z() / 2}, size, draw.uniform(0, M_PI), 0.5f));
  }
}

MovingObject objectOfKind(const std::string& kind) {
  MovingObject o;
  o.kind = kind;
  if (kind == "pedestrian") {
    o.shape = ObjectShape::kCylinder;
    o.size = {0.5, 0.5, 1.75};
    o.reflectivity = 0.3f;
    o.motion.speed = 1.3;
  } else if (kind == "cyclist") {
    o.shape = ObjectShape::kBox;
    o.size = {1.8, 0.6, 1.7};
    o.reflectivity = 0.4f;
    o.motion.speed = 4.5;
  } else if (kind == "car") {
    o.shape = ObjectShape::kBox;
    o.size = {4.5, 1.8, 1.5};
    o.reflectivity = 0.6f;
    o.motion.speed = 10;
  } else if (kind == "truck") {
    o.shape = ObjectShape::kBox;
    o.size = {10, 2.5, 3.5};
    o.reflectivity = 0.5f;
    o.motion.speed = 9;
  } else {
    throw std::invalid_argument("unknown object kind '" + kind +
                                "' (known: pedestrian, cyclist, car, truck)");
  }
  return o;
}

void generateCrowd(const CrowdSpec& s, uint64_t seed, std::vector<MovingObject>* out) {
  Draw draw(seed, kStreamObjects * 100 + 1);
  std::vector<Eigen::Vector2d> placed;
  for (int i = 0; i < s.count; ++i) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double r = draw.uniform(s.radius_min, s.radius_max);
      const double a = draw.uniform(-M_PI, M_PI);
      const Eigen::Vector2d p(r * std::cos(a), r * std::sin(a));
      bool free = true;  // keep people apart, with room for the wander
      for (const auto& q : placed) free = free && (p - q).norm() > 0.8 + 2 * s.wander;
      if (!free) continue;
      placed.push_back(p);
      MovingObject o = objectOfKind("pedestrian");
      o.motion.kind = ObjectMotion::Kind::kFollowSensor;
      o.motion.along = p.x();
      o.motion.lateral = p.y();
      o.motion.wander = s.wander;
      out->push_back(o);
      break;
    }
  }
}

void generateWalkers(const WalkersSpec& s, uint64_t seed, std::vector<MovingObject>* out) {
  Draw draw(seed, kStreamObjects * 100 + 2);
  for (int i = 0; i < s.count; ++i) {
    MovingObject o = objectOfKind("pedestrian");
    const int corners = 2 + static_cast<int>(draw.uniform(0, 3));
    for (int c = 0; c < corners; ++c)
      o.motion.waypoints.emplace_back(draw.uniform(s.min.x(), s.max.x()),
                                      draw.uniform(s.min.y(), s.max.y()));
    o.motion.speed = draw.uniform(s.speed_min, s.speed_max);
    o.motion.phase = draw.uniform(0, 50);
    out->push_back(o);
  }
}

void generateTraffic(const LaneSpec& s, uint64_t seed, std::vector<MovingObject>* out) {
  Draw draw(seed, kStreamObjects * 100 + 3 + static_cast<uint64_t>(std::abs(s.from.y()) * 10));
  const double lane_length = (s.to - s.from).norm();
  for (int i = 0; i < s.count; ++i) {
    MovingObject o = objectOfKind(draw.uniform(0, 1) < s.truck_share ? "truck" : "car");
    // One way along the lane; the closing segment back to the start runs off to the side so that
    // returning vehicles do not drive through the oncoming lane.
    const Eigen::Vector2d dir = (s.to - s.from) / lane_length;
    const Eigen::Vector2d away(-dir.y() * 200, dir.x() * 200);
    o.motion.waypoints = {s.from, s.to, s.to + away, s.from + away};
    o.motion.loop = true;
    o.motion.speed = draw.uniform(s.speed_min, s.speed_max);
    o.motion.phase = lane_length * i / std::max(1, s.count) + draw.uniform(0, 10);
    out->push_back(o);
  }
}

}  // namespace stlio::sim
