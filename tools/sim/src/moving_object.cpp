#include "stlio/sim/moving_object.hpp"

#include <cmath>

#include "stlio/sim/trajectory.hpp"

namespace stlio::sim {
namespace {

// Walks a polyline: position and heading after `distance` metres, wrapping or ping-ponging.
void walk(const std::vector<Eigen::Vector2d>& pts, bool loop, double distance,
          Eigen::Vector2d* position, double* heading) {
  if (pts.size() == 1) {
    *position = pts.front();
    *heading = 0;
    return;
  }
  std::vector<Eigen::Vector2d> path = pts;
  if (loop) path.push_back(pts.front());
  double total = 0;
  for (size_t i = 1; i < path.size(); ++i) total += (path[i] - path[i - 1]).norm();
  bool backwards = false;
  if (loop) {
    distance = std::fmod(distance, total);
  } else {
    distance = std::fmod(distance, 2 * total);
    if (distance > total) {
      distance = 2 * total - distance;
      backwards = true;
    }
  }
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const double len = d.norm();
    if (distance <= len || i + 1 == path.size()) {
      *position = path[i - 1] + d * std::min(1.0, distance / len);
      *heading = std::atan2(d.y(), d.x()) + (backwards ? M_PI : 0.0);
      return;
    }
    distance -= len;
  }
}

}  // namespace

void MovingObject::pose(double t, const Trajectory& sensor, Eigen::Vector3d* position,
                        double* yaw) const {
  if (motion.kind == ObjectMotion::Kind::kPath) {
    Eigen::Vector2d xy;
    walk(motion.waypoints, motion.loop,
         motion.phase + motion.speed * std::max(0.0, t - motion.start_time), &xy, yaw);
    *position = Eigen::Vector3d(xy.x(), xy.y(), 0);
    return;
  }
  const Eigen::Isometry3d body = sensor.pose(t);
  const Eigen::Vector3d forward = body.linear().col(0);
  const double heading = std::atan2(forward.y(), forward.x());
  // Wander: two slow incommensurate sines, phase-shifted by the object id.
  const double w = motion.wander;
  const double da = w * std::sin(0.31 * t + 1.7 * id), dl = w * std::sin(0.23 * t + 2.9 * id);
  const double a = motion.along + da, l = motion.lateral + dl;
  const double c = std::cos(heading), s = std::sin(heading);
  *position = Eigen::Vector3d(body.translation().x() + c * a - s * l,
                              body.translation().y() + s * a + c * l, 0);
  *yaw = heading;
}

std::optional<SurfaceHit> MovingObject::intersect(const Ray& ray, const Eigen::Vector3d& position,
                                                  double yaw) const {
  if (shape == ObjectShape::kCylinder) {
    Cylinder c;
    c.center = position.head<2>();
    c.z_min = position.z();
    c.z_max = position.z() + size.z();
    c.radius = 0.5 * size.x();
    return c.intersect(ray);
  }
  Box b;
  b.center = position + Eigen::Vector3d(0, 0, 0.5 * size.z());
  b.half_size = 0.5 * size;
  b.yaw = yaw;
  return b.intersect(ray);
}

double MovingObject::boundingRadius() const {
  return 0.5 * std::sqrt(size.x() * size.x() + size.y() * size.y()) + size.z();
}

}  // namespace stlio::sim
