#include "stlio/sim/shapes.hpp"

#include <algorithm>
#include <cmath>

namespace stlio::sim {
namespace {
constexpr double kMinRange = 1e-6;  // ignore hits at the ray origin itself
}

bool Aabb::hit(const Ray& ray, const Eigen::Vector3d& inv, double max_range) const {
  double t0 = kMinRange, t1 = max_range;
  for (int a = 0; a < 3; ++a) {
    double tn = (min[a] - ray.origin[a]) * inv[a];
    double tf = (max[a] - ray.origin[a]) * inv[a];
    if (tn > tf) std::swap(tn, tf);
    // NaN (0 * inf on a face) must not widen the interval: the comparisons keep t0/t1.
    if (tn > t0) t0 = tn;
    if (tf < t1) t1 = tf;
    if (t0 > t1) return false;
  }
  return true;
}

std::optional<SurfaceHit> Box::intersect(const Ray& ray) const {
  // Work in the box frame: rotate by -yaw about the centre.
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d0 = ray.origin - center;
  const Eigen::Vector3d o(c * d0.x() + s * d0.y(), -s * d0.x() + c * d0.y(), d0.z());
  const Eigen::Vector3d d(c * ray.direction.x() + s * ray.direction.y(),
                          -s * ray.direction.x() + c * ray.direction.y(), ray.direction.z());
  double t_near = -1e300, t_far = 1e300;
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > half_size[a]) return std::nullopt;
      continue;
    }
    double tn = (-half_size[a] - o[a]) / d[a];
    double tf = (half_size[a] - o[a]) / d[a];
    if (tn > tf) std::swap(tn, tf);
    if (tn > t_near) {
      t_near = tn;
      axis = a;
    }
    t_far = std::min(t_far, tf);
    if (t_near > t_far) return std::nullopt;
  }
  if (axis < 0 || t_near < kMinRange) return std::nullopt;  // origin inside: no visible face
  Eigen::Vector3d local_normal = Eigen::Vector3d::Zero();
  local_normal[axis] = d[axis] > 0 ? -1.0 : 1.0;
  SurfaceHit hit;
  hit.range = t_near;
  hit.normal = Eigen::Vector3d(c * local_normal.x() - s * local_normal.y(),
                               s * local_normal.x() + c * local_normal.y(), local_normal.z());
  return hit;
}

double Box::distance(const Eigen::Vector3d& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d0 = p - center;
  const Eigen::Vector3d q(std::abs(c * d0.x() + s * d0.y()), std::abs(-s * d0.x() + c * d0.y()),
                          std::abs(d0.z()));
  const Eigen::Vector3d outside = (q - half_size).cwiseMax(0.0);
  if (outside.squaredNorm() > 0) return outside.norm();
  return (half_size - q).minCoeff();  // inside: distance to the nearest face
}

Aabb Box::bounds() const {
  const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
  const Eigen::Vector3d extent(c * half_size.x() + s * half_size.y(),
                               s * half_size.x() + c * half_size.y(), half_size.z());
  return {center - extent, center + extent};
}

std::optional<SurfaceHit> Cylinder::intersect(const Ray& ray) const {
  std::optional<SurfaceHit> best;
  auto consider = [&](double t, const Eigen::Vector3d& n) {
    if (t >= kMinRange && (!best || t < best->range)) best = SurfaceHit{t, n};
  };
  const Eigen::Vector2d o = ray.origin.head<2>() - center;
  const Eigen::Vector2d d = ray.direction.head<2>();
  const double a = d.squaredNorm();
  if (a > 1e-18) {
    const double b = o.dot(d), c = o.squaredNorm() - radius * radius;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double root = std::sqrt(disc);
      for (double t : {(-b - root) / a, (-b + root) / a}) {
        const double z = ray.origin.z() + t * ray.direction.z();
        if (z >= z_min && z <= z_max) {
          const Eigen::Vector2d radial = (o + t * d) / radius;
          consider(t, Eigen::Vector3d(radial.x(), radial.y(), 0));
          break;  // the nearer root is the visible one when it lies on the side
        }
      }
    }
  }
  if (std::abs(ray.direction.z()) > 1e-15) {
    for (double zc : {z_min, z_max}) {
      const double t = (zc - ray.origin.z()) / ray.direction.z();
      const Eigen::Vector2d q = o + t * d;
      if (q.squaredNorm() <= radius * radius)
        consider(t, Eigen::Vector3d(0, 0, zc == z_max ? 1.0 : -1.0));
    }
  }
  return best;
}

double Cylinder::distance(const Eigen::Vector3d& p) const {
  const double radial = (p.head<2>() - center).norm() - radius;
  const double vertical = std::max(z_min - p.z(), p.z() - z_max);
  if (radial <= 0 && vertical <= 0) return std::min(-radial, -vertical);
  return std::hypot(std::max(radial, 0.0), std::max(vertical, 0.0));
}

Aabb Cylinder::bounds() const {
  return {Eigen::Vector3d(center.x() - radius, center.y() - radius, z_min),
          Eigen::Vector3d(center.x() + radius, center.y() + radius, z_max)};
}

std::optional<SurfaceHit> GroundPlane::intersect(const Ray& ray) const {
  if (std::abs(ray.direction.z()) < 1e-15) return std::nullopt;
  const double t = (height - ray.origin.z()) / ray.direction.z();
  if (t < kMinRange) return std::nullopt;
  return SurfaceHit{t, Eigen::Vector3d(0, 0, ray.origin.z() >= height ? 1.0 : -1.0)};
}

}  // namespace stlio::sim
