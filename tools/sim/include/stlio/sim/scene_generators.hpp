#pragma once
// Procedural scene pieces, deterministic by seed: a street lined with buildings, a tunnel, a
// scatter of poles and boxes, a crowd around the sensor, random walkers and lanes of traffic.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "stlio/sim/moving_object.hpp"
#include "stlio/sim/world.hpp"

namespace stlio::sim {

struct StreetSpec {
  Eigen::Vector2d start = {-20, 0};  // centre line start; the street runs along +x
  double length = 200;
  double half_width = 8;  // kerb to kerb / 2; buildings stand beyond the sidewalk
  double sidewalk = 3;
  double pole_spacing = 15;        // 0: none
  double tree_spacing = 20;        // 0: none
  double parked_car_share = 0.4;   // share of kerb length with parked cars
  double cross_street_every = 80;  // m between side streets (gaps in the buildings); 0: none
};
void generateStreet(const StreetSpec& spec, uint64_t seed, std::vector<StaticPrimitive>* out);

struct TunnelSpec {
  Eigen::Vector2d start = {0, 0};  // entrance centre; the tunnel runs along +x
  double length = 600, width = 10, height = 6, wall_thickness = 0.5;
  double feature_spacing = 0;  // small wall fixtures every N m (0: perfectly featureless)
};
void generateTunnel(const TunnelSpec& spec, std::vector<StaticPrimitive>* out);

struct ScatterSpec {
  Eigen::Vector2d min = {-30, -30}, max = {30, 30};
  int poles = 10, boxes = 4;
  Eigen::Vector2d keep_clear_min = {0, 0}, keep_clear_max = {0, 0};  // e.g. the walking path
};
void generateScatter(const ScatterSpec& spec, uint64_t seed, std::vector<StaticPrimitive>* out);

// Default shape, size and reflectivity for an object kind: pedestrian, cyclist, car, truck.
MovingObject objectOfKind(const std::string& kind);  // throws std::invalid_argument

struct CrowdSpec {
  int count = 20;
  double radius_min = 1.5, radius_max = 7;  // distance from the sensor
  double wander = 0.6;                      // m of slow relative wander
};
void generateCrowd(const CrowdSpec& spec, uint64_t seed, std::vector<MovingObject>* out);

struct WalkersSpec {
  int count = 10;
  Eigen::Vector2d min = {-20, -20}, max = {20, 20};
  double speed_min = 0.8, speed_max = 1.6;
};
void generateWalkers(const WalkersSpec& spec, uint64_t seed, std::vector<MovingObject>* out);

struct LaneSpec {
  Eigen::Vector2d from = {0, 0}, to = {100, 0};
  int count = 4;
  double speed_min = 6, speed_max = 12;
  double truck_share = 0.2;
};
void generateTraffic(const LaneSpec& spec, uint64_t seed, std::vector<MovingObject>* out);

}  // namespace stlio::sim
