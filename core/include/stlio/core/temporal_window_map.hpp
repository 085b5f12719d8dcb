#pragma once
// The temporal sliding-window map M_t: the last `window_seconds` of world points, each with its
// time and the frame it came from, for the spatio-temporal normal's neighbour search.
//
// The window is counted in seconds, not frames (the public reference code counts frames, so its
// time span changes with the sensor rate). Whole frames expire together, oldest first, and a point
// cap bounds the memory whatever the scan rate or density.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace stlio {

struct TemporalWindowMapConfig {
  double window_seconds = 1.5;  // frames with frame_time < now - window_seconds expire
  double cell_size = 0.5;       // hash-grid cell (m); set it to the usual query radius
  size_t max_points = 500000;   // memory cap: oldest frames are dropped first beyond it
};

struct Neighbour {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world frame (m)
  double time = 0.0;                                // absolute (s)
  uint64_t frame_id = 0;                            // the insertFrame() call it came from
  uint32_t index = 0;           // position among the frame's stored (finite) points
  double squared_distance = 0;  // to the query (m^2)
};

class TemporalWindowMap {
 public:
  // Throws std::invalid_argument on a non-positive window or cell size, or a zero point cap.
  explicit TemporalWindowMap(const TemporalWindowMapConfig& config = {});
  ~TemporalWindowMap();
  TemporalWindowMap(TemporalWindowMap&&) noexcept;
  TemporalWindowMap& operator=(TemporalWindowMap&&) noexcept;

  // Appends one frame (ids count up from 0, one per call, empty frames included). Non-finite
  // points are skipped. Frames must come in non-decreasing frame_time (expiry pops from the
  // front); throws std::invalid_argument otherwise or when the two vectors differ in size.
  // Returns the new frame's id. If the cap is exceeded, the oldest frames are dropped; a frame
  // larger than the cap on its own keeps only its first max_points points.
  uint64_t insertFrame(double frame_time, const std::vector<Eigen::Vector3d>& world_points,
                       const std::vector<double>& point_times);

  // Drops every frame with frame_time < now - window_seconds.
  void expire(double now);

  // The up to max_neighbours points nearest q within `radius` (inclusive), sorted by distance,
  // ties by insertion order (frame id, then index), so the result is deterministic. `out` is
  // cleared first and is the only memory the query may grow; keep it between calls.
  void radiusNeighbours(const Eigen::Vector3d& q, double radius, size_t max_neighbours,
                        std::vector<Neighbour>& out) const;

  size_t pointCount() const;
  size_t frameCount() const;
  double oldestFrameTime() const;  // NaN when empty
  size_t memoryBytes() const;      // heap held (an estimate from capacities)
  void clear();
  const TemporalWindowMapConfig& config() const { return config_; }

 private:
  void popOldestFrame();

  struct Impl;
  TemporalWindowMapConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stlio
