#include "stlio/core/temporal_window_map.hpp"

#include <tsl/robin_map.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>

#include "voxel_key.hpp"

namespace stlio {
namespace {

// A point's place in the map: frames live in a deque with consecutive ids, so the id gives the
// frame in O(1) and (frame_id, index) is also the insertion order used to break distance ties.
struct Entry {
  uint64_t frame_id;
  uint32_t index;
};

struct Frame {
  uint64_t id = 0;
  double time = 0.0;
  std::vector<Eigen::Vector3d> points;  // contiguous, so a frame is freed in one go
  std::vector<double> times;
  std::vector<VoxelKey> cells;  // every cell this frame put a point in, each once
};

bool closer(const Neighbour& a, const Neighbour& b) {
  if (a.squared_distance != b.squared_distance) return a.squared_distance < b.squared_distance;
  if (a.frame_id != b.frame_id) return a.frame_id < b.frame_id;
  return a.index < b.index;
}

}  // namespace

struct TemporalWindowMap::Impl {
  std::deque<Frame> frames;
  tsl::robin_map<VoxelKey, std::vector<Entry>, VoxelKeyHash> cells;
  uint64_t next_id = 0;
  size_t points = 0;
  double inverse_cell = 1.0;
};

TemporalWindowMap::TemporalWindowMap(const TemporalWindowMapConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config.window_seconds > 0.0))
    throw std::invalid_argument("TemporalWindowMap: window_seconds must be positive, got " +
                                std::to_string(config.window_seconds));
  if (!(config.cell_size > 0.0))
    throw std::invalid_argument("TemporalWindowMap: cell_size must be positive, got " +
                                std::to_string(config.cell_size));
  if (config.max_points == 0)
    throw std::invalid_argument("TemporalWindowMap: max_points must be positive");
  impl_->inverse_cell = 1.0 / config.cell_size;
}

TemporalWindowMap::~TemporalWindowMap() = default;
TemporalWindowMap::TemporalWindowMap(TemporalWindowMap&&) noexcept = default;
TemporalWindowMap& TemporalWindowMap::operator=(TemporalWindowMap&&) noexcept = default;

uint64_t TemporalWindowMap::insertFrame(double frame_time,
                                        const std::vector<Eigen::Vector3d>& world_points,
                                        const std::vector<double>& point_times) {
  if (world_points.size() != point_times.size())
    throw std::invalid_argument("TemporalWindowMap: points and times differ in size");
  if (!std::isfinite(frame_time) ||
      (!impl_->frames.empty() && frame_time < impl_->frames.back().time))
    throw std::invalid_argument("TemporalWindowMap: frame times must be finite, non-decreasing");

  // Make room first, so the new frame is never the one dropped for the cap.
  const size_t budget = std::min(world_points.size(), config_.max_points);
  while (!impl_->frames.empty() && impl_->points + budget > config_.max_points) popOldestFrame();

  Frame& f = impl_->frames.emplace_back();
  f.id = impl_->next_id++;
  f.time = frame_time;
  f.points.reserve(budget);
  f.times.reserve(budget);
  for (size_t i = 0; i < world_points.size() && f.points.size() < budget; ++i) {
    if (!std::isfinite(point_times[i])) continue;
    const std::optional<VoxelKey> key = voxelKeyOf(world_points[i], impl_->inverse_cell);
    if (!key) continue;
    std::vector<Entry>& cell = impl_->cells[*key];
    // Entries are appended in insertion order, so "first touch by this frame" is a check of the
    // last entry; that keeps f.cells duplicate-free without a set.
    if (cell.empty() || cell.back().frame_id != f.id) f.cells.push_back(*key);
    cell.push_back(Entry{f.id, static_cast<uint32_t>(f.points.size())});
    f.points.push_back(world_points[i]);
    f.times.push_back(point_times[i]);
  }
  impl_->points += f.points.size();
  return f.id;
}

void TemporalWindowMap::popOldestFrame() {
  const Frame& f = impl_->frames.front();
  for (const VoxelKey& key : f.cells) {
    const auto it = impl_->cells.find(key);
    if (it == impl_->cells.end()) continue;
    std::vector<Entry>& cell = it.value();
    // The oldest frame's entries are a prefix of every cell (append order = frame order).
    size_t n = 0;
    while (n < cell.size() && cell[n].frame_id == f.id) ++n;
    cell.erase(cell.begin(), cell.begin() + static_cast<std::ptrdiff_t>(n));
    if (cell.empty()) impl_->cells.erase(it);
  }
  impl_->points -= f.points.size();
  impl_->frames.pop_front();
}

void TemporalWindowMap::expire(double now) {
  const double oldest_kept = now - config_.window_seconds;
  while (!impl_->frames.empty() && impl_->frames.front().time < oldest_kept) popOldestFrame();
}

void TemporalWindowMap::radiusNeighbours(const Eigen::Vector3d& q, double radius,
                                         size_t max_neighbours, std::vector<Neighbour>& out) const {
  out.clear();
  if (!(radius > 0.0) || max_neighbours == 0 || impl_->frames.empty()) return;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
  const std::optional<VoxelKey> lo = voxelKeyOf(q - r, impl_->inverse_cell);
  const std::optional<VoxelKey> hi = voxelKeyOf(q + r, impl_->inverse_cell);
  if (!lo || !hi) return;  // non-finite query or beyond the grid
  const double r2 = radius * radius;
  const uint64_t first_id = impl_->frames.front().id;
  for (int32_t x = lo->x; x <= hi->x; ++x)
    for (int32_t y = lo->y; y <= hi->y; ++y)
      for (int32_t z = lo->z; z <= hi->z; ++z) {
        const auto it = impl_->cells.find(VoxelKey{x, y, z});
        if (it == impl_->cells.end()) continue;
        for (const Entry& e : it->second) {
          const Frame& f = impl_->frames[static_cast<size_t>(e.frame_id - first_id)];
          const Eigen::Vector3d& p = f.points[e.index];
          const double d2 = (p - q).squaredNorm();
          if (d2 > r2) continue;
          out.push_back(Neighbour{p, f.times[e.index], e.frame_id, e.index, d2});
        }
      }
  // `closer` is a strict total order, so partial_sort gives one answer whatever the cell order.
  const size_t keep = std::min(max_neighbours, out.size());
  std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(keep), out.end(),
                    closer);
  out.resize(keep);
}

size_t TemporalWindowMap::pointCount() const { return impl_->points; }
size_t TemporalWindowMap::frameCount() const { return impl_->frames.size(); }

double TemporalWindowMap::oldestFrameTime() const {
  return impl_->frames.empty() ? std::numeric_limits<double>::quiet_NaN()
                               : impl_->frames.front().time;
}

void TemporalWindowMap::clear() {
  impl_->frames.clear();
  impl_->cells.clear();
  impl_->points = 0;  // ids keep counting, so a Neighbour never names two different frames
}

size_t TemporalWindowMap::memoryBytes() const {
  const Impl& m = *impl_;
  // A robin_map bucket: the value and its distance from the ideal bucket, padded.
  size_t bytes = m.cells.bucket_count() * (sizeof(std::pair<VoxelKey, std::vector<Entry>>) + 8);
  for (const auto& [key, entries] : m.cells) bytes += entries.capacity() * sizeof(Entry);
  for (const Frame& f : m.frames)
    bytes += sizeof(Frame) + f.points.capacity() * sizeof(Eigen::Vector3d) +
             f.times.capacity() * sizeof(double) + f.cells.capacity() * sizeof(VoxelKey);
  return bytes;
}

}  // namespace stlio
