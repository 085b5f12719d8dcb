#pragma once
// Geometric primitives of the simulated world, their ray intersection and surface distance.
#include <Eigen/Core>
#include <optional>

namespace stlio::sim {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit length
};

struct SurfaceHit {
  double range = 0;  // metres along the ray
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
  void extend(const Aabb& o) {
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
  }
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  // Slab test; true when the ray meets the box within (0, max_range).
  bool hit(const Ray& ray, const Eigen::Vector3d& inverse_direction, double max_range) const;
};

// A box standing on its own axes, turned about +z by `yaw`.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Constant(0.5);
  double yaw = 0;
  std::optional<SurfaceHit> intersect(const Ray& ray) const;
  double distance(const Eigen::Vector3d& p) const;  // to the surface, >= 0
  Aabb bounds() const;
};

// An upright cylinder with caps.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double z_min = 0, z_max = 1, radius = 0.5;
  std::optional<SurfaceHit> intersect(const Ray& ray) const;
  double distance(const Eigen::Vector3d& p) const;
  Aabb bounds() const;
};

// The infinite horizontal plane z = height.
struct GroundPlane {
  double height = 0;
  std::optional<SurfaceHit> intersect(const Ray& ray) const;
  double distance(const Eigen::Vector3d& p) const { return std::abs(p.z() - height); }
};

}  // namespace stlio::sim
