#pragma once
// The simulated world: static primitives in a bounding-volume hierarchy, an optional ground
// plane and the moving objects. Rays are cast at their own time.
#include <cstdint>
#include <optional>
#include <vector>

#include "stlio/sim/moving_object.hpp"
#include "stlio/sim/shapes.hpp"

namespace stlio::sim {

class Trajectory;

struct StaticPrimitive {
  enum class Kind { kBox, kCylinder } kind = Kind::kBox;
  Box box;
  Cylinder cylinder;
  float reflectivity = 0.5f;
  Aabb bounds() const { return kind == Kind::kBox ? box.bounds() : cylinder.bounds(); }
  std::optional<SurfaceHit> intersect(const Ray& r) const {
    return kind == Kind::kBox ? box.intersect(r) : cylinder.intersect(r);
  }
  double distance(const Eigen::Vector3d& p) const {
    return kind == Kind::kBox ? box.distance(p) : cylinder.distance(p);
  }
};

struct WorldHit {
  double range = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  float reflectivity = 0;
  uint16_t object_id = 0;  // 0: static structure
};

// Moving objects sampled densely over one sweep, so a ray's query costs an interpolation
// (0.5 ms steps: < 1 um from the exact pose at the speeds and accelerations simulated here).
class ObjectSnapshot {
 public:
  ObjectSnapshot(const std::vector<MovingObject>& objects, const Trajectory& sensor, double t0,
                 double t1);
  const Aabb& sweptBounds(size_t object) const { return swept_[object]; }
  void pose(size_t object, double t, Eigen::Vector3d* position, double* yaw) const;

 private:
  double t0_, step_;
  size_t samples_;
  std::vector<Eigen::Vector4d> track_;  // per object, samples_ entries of (x, y, z, yaw)
  std::vector<Aabb> swept_;
};

class World {
 public:
  World(std::optional<GroundPlane> ground, std::vector<StaticPrimitive> statics,
        std::vector<MovingObject> objects);

  const std::vector<MovingObject>& objects() const { return objects_; }
  const std::vector<StaticPrimitive>& statics() const { return statics_; }

  // Nearest surface along the ray within max_range, objects placed at time t.
  std::optional<WorldHit> cast(const Ray& ray, double max_range, double t,
                               const ObjectSnapshot& snapshot) const;
  // Distance from p to the nearest static surface (ground included).
  double staticDistance(const Eigen::Vector3d& p) const;

 private:
  struct Node {
    Aabb bounds;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int first = 0, count = 0;   // leaf: range in order_
  };
  int build(int first, int count);

  std::optional<GroundPlane> ground_;
  std::vector<StaticPrimitive> statics_;
  std::vector<MovingObject> objects_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace stlio::sim
