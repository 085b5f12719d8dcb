#include "stlio/sim/sweep.hpp"

#include <cmath>

#include "stlio/sim/random.hpp"
#include "stlio/sim/trajectory.hpp"
#include "stlio/sim/world.hpp"

namespace stlio::sim {

SimulatedSweep simulateSweep(const World& world, const Trajectory& trajectory,
                             const SensorSpec& sensor, uint64_t seed, uint64_t sweep_index) {
  SimulatedSweep sweep;
  sweep.index = sweep_index;
  sweep.start_time = sweep_index / sensor.rate;
  const std::vector<Firing> firings = sweepFirings(sensor, sweep_index);
  sweep.end_time = sweep.start_time + (firings.empty() ? 0.0 : firings.back().time);
  const ObjectSnapshot objects(world.objects(), trajectory, sweep.start_time,
                               sweep.start_time + 1.0 / sensor.rate);
  // Counter-based noise keyed by (sweep, ray): identical output whatever the threading.
  const CounterRng noise(seed, kStreamRangeNoise), dropout(seed, kStreamDropout),
      speckle(seed, kStreamIntensity);
  const uint64_t key_base = sweep_index << 24;

  sweep.rays.reserve(firings.size());
  for (size_t i = 0; i < firings.size(); ++i) {
    RayReturn ray;
    ray.firing = firings[i];
    const double t = sweep.start_time + ray.firing.time;
    const Eigen::Isometry3d world_T_lidar = trajectory.pose(t) * sensor.body_T_lidar;
    const Ray world_ray{world_T_lidar.translation(), world_T_lidar.linear() * ray.firing.direction};
    const auto hit = world.cast(world_ray, sensor.range_max + 1.0, t, objects);
    const uint64_t key = key_base + i;
    if (hit && dropout.uniform(key) >= sensor.dropout) {
      const double range = hit->range + sensor.range_sigma * noise.gaussian(key);
      if (range >= sensor.range_min && range <= sensor.range_max) {
        ray.returned = true;
        const Eigen::Vector3d local = ray.firing.direction * range;
        ray.point = local.cast<float>();
        ray.world_point = world_T_lidar * local;
        const double incidence = std::abs(hit->normal.dot(world_ray.direction));
        const double jitter = 0.9 + 0.2 * speckle.uniform(key);
        ray.intensity = static_cast<float>(
            std::min(255.0, 255.0 * hit->reflectivity * (0.3 + 0.7 * incidence) * jitter));
        ray.reflectivity = static_cast<uint8_t>(std::lround(255.0 * hit->reflectivity));
        ray.object_id = hit->object_id;
      }
    }
    sweep.rays.push_back(ray);
  }
  return sweep;
}

}  // namespace stlio::sim
