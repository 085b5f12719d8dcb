#pragma once
// Pedestrians, cars and trucks on scripted paths, or keeping station around the sensor.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "stlio/sim/shapes.hpp"

namespace stlio::sim {

class Trajectory;

enum class ObjectShape { kBox, kCylinder };

struct ObjectMotion {
  enum class Kind { kPath, kFollowSensor } kind = Kind::kPath;
  // kPath: waypoints (world x-y) walked at `speed` from `start_time`, starting `phase` metres
  // along the path; then repeated (`loop`) or walked back and forth.
  std::vector<Eigen::Vector2d> waypoints;
  double speed = 1.3;
  double start_time = 0;  // s since the sequence start; the object waits at its start before
  double phase = 0;
  bool loop = true;
  // kFollowSensor: held at (along, lateral) in the sensor's heading frame, plus a slow wander
  // of `wander` metres so that the crowd does not move as one rigid body.
  double along = 10, lateral = 0, wander = 0;
};

struct MovingObject {
  uint16_t id = 1;  // ground-truth object id, >= 1
  std::string kind = "pedestrian";
  ObjectShape shape = ObjectShape::kCylinder;
  Eigen::Vector3d size = {0.5, 0.5, 1.75};  // box: length, width, height; cylinder: 2r, 2r, h
  float reflectivity = 0.3f;
  ObjectMotion motion;

  // Position of the footprint centre on the ground and heading, at time t (s since start).
  void pose(double t, const Trajectory& sensor, Eigen::Vector3d* position, double* yaw) const;
  // Ray intersection with the object placed at (position, yaw).
  std::optional<SurfaceHit> intersect(const Ray& ray, const Eigen::Vector3d& position,
                                      double yaw) const;
  double boundingRadius() const;  // of the object around its footprint centre (3-D)
};

}  // namespace stlio::sim
