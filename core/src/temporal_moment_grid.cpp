#include "stlio/core/temporal_moment_grid.hpp"

#include <tsl/robin_map.h>

#include <bitset>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include "recent_keys.hpp"
#include "voxel_key.hpp"

namespace stlio {
namespace {

// Moments of a set of points about an origin (cell centre, reference time), time unscaled.
// Stored unaligned: with AVX, Eigen aligns 4-vectors to 32 bytes, which padded a frame's share
// of a cell from 176 to 224 bytes (M_t +12 %); unaligned loads cost nothing measurable here.
struct Moments {
  double count = 0;
  Eigen::Matrix<double, 4, 1, Eigen::DontAlign> sum = Eigen::Vector4d::Zero();
  Eigen::Matrix<double, 4, 4, Eigen::DontAlign> outer = Eigen::Matrix4d::Zero();

  // Adds (sign +1) or removes (-1) `m`, taken about an origin `shift` away from this one's
  // (shift = m's origin - this origin): sum (v + s) (v + s)^T expanded.
  void add(const Moments& m, const Eigen::Vector4d& shift, double sign) {
    count += sign * m.count;
    sum += sign * (m.sum + m.count * shift);
    outer += sign * (m.outer + shift * m.sum.transpose() + m.sum * shift.transpose() +
                     m.count * shift * shift.transpose());
  }
};

// One frame's points in one cell, about (cell centre, frame time). Kept with the frame, not the
// cell, so they are freed when the frame expires: per-cell lists of moments kept the capacity of
// the busiest time a slot ever saw, and grew with the run (219 MB after 10 min of a street).
struct FrameShare {
  uint32_t slot = 0;  // the cell
  Moments moments;
};

struct Frame {
  uint64_t id = 0;
  double time = 0;
  size_t points = 0;
  std::vector<FrameShare> shares;  // one per cell the frame touched, each cell once
};

// A cell's reference to a frame's share: frames are consecutive ids in a deque, so the frame is
// found by id arithmetic.
struct ShareRef {
  uint64_t frame_id = 0;
  uint32_t index = 0;  // in that frame's `shares`
};

// Cells live in a vector (the hash map holds their index, so its buckets stay small); an emptied
// cell's slot is reused. References are appended in frame order and expire from the front:
// `first` skips the expired ones, compacted now and then instead of shifting every frame.
struct Cell {
  VoxelKey key;
  uint64_t pending_frame = UINT64_MAX;  // the frame being inserted has a share here if equal,
  uint32_t pending_index = 0;           // accumulated at this index of insertFrame's list
  double ref_time = 0;                  // time origin of `all`
  Moments all;                          // every live share, about (cell centre, ref_time)
  uint64_t frame_bits = 0;
  std::vector<ShareRef> shares;
  size_t first = 0;  // shares[first..] are live
  bool empty() const { return first == shares.size(); }
  size_t live() const { return shares.size() - first; }
  const ShareRef& oldest() const { return shares[first]; }
  void popOldest() {
    if (++first * 2 > shares.size() + 8) {
      shares.erase(shares.begin(), shares.begin() + static_cast<std::ptrdiff_t>(first));
      first = 0;
    }
  }
  // Freed slot: a list grown by a long-lived cell (the sensor standing still) is given back,
  // so what a slot holds does not ratchet up over the run.
  void clear() {
    if (shares.capacity() > 32)
      std::vector<ShareRef>().swap(shares);
    else
      shares.clear();
    first = 0;
  }
};

struct Pending {  // insertFrame's share of one cell, before it is filed
  uint32_t slot = 0;
  Moments moments;
};

// Aggregates are re-referenced after this long, so their time moments never grow large.
constexpr double kRebaseSeconds = 10.0;

uint64_t frameBit(uint64_t frame_id) { return uint64_t{1} << (frame_id % 64); }

Eigen::Vector4d shiftOf(double time, double ref_time) {
  return Eigen::Vector4d(0, 0, 0, time - ref_time);
}

}  // namespace

struct TemporalMomentGrid::Impl {
  tsl::robin_map<VoxelKey, uint32_t, VoxelKeyHash> index;
  std::vector<Cell> cells;
  std::vector<uint32_t> free_cells;
  std::deque<Frame> frames;
  uint64_t next_id = 0;
  size_t points = 0;
  double inverse_cell = 1.0;
  std::vector<Pending> pending;  // insertFrame's scratch, kept to spare the allocation

  const Frame& frameOf(const ShareRef& r) const {
    return frames[static_cast<size_t>(r.frame_id - frames.front().id)];
  }

  void rebuild(Cell& c) const {
    c.ref_time = frameOf(c.oldest()).time;
    c.all = Moments{};
    c.frame_bits = 0;
    for (size_t i = c.first; i < c.shares.size(); ++i) {
      const Frame& f = frameOf(c.shares[i]);
      c.all.add(f.shares[c.shares[i].index].moments, shiftOf(f.time, c.ref_time), 1.0);
      c.frame_bits |= frameBit(f.id);
    }
  }
};

TemporalMomentGrid::TemporalMomentGrid(const TemporalMomentGridConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  if (!(config.window_seconds > 0.0))
    throw std::invalid_argument("TemporalMomentGrid: window_seconds must be positive, got " +
                                std::to_string(config.window_seconds));
  if (!(config.cell_size > 0.0))
    throw std::invalid_argument("TemporalMomentGrid: cell_size must be positive, got " +
                                std::to_string(config.cell_size));
  impl_->inverse_cell = 1.0 / config.cell_size;
}

TemporalMomentGrid::~TemporalMomentGrid() = default;
TemporalMomentGrid::TemporalMomentGrid(TemporalMomentGrid&&) noexcept = default;
TemporalMomentGrid& TemporalMomentGrid::operator=(TemporalMomentGrid&&) noexcept = default;

std::optional<GridCell> TemporalMomentGrid::cellOf(const Eigen::Vector3d& p) const {
  // The block's lowest corner cell: the 2 x 2 x 2 cells whose centres surround p.
  const Eigen::Vector3d shifted = p - Eigen::Vector3d::Constant(0.5 * config_.cell_size);
  const std::optional<VoxelKey> k = voxelKeyOf(shifted, impl_->inverse_cell);
  if (!k) return std::nullopt;
  return GridCell{k->x, k->y, k->z};
}

void TemporalMomentGrid::insertFrame(double frame_time,
                                     const std::vector<Eigen::Vector3d>& world_points,
                                     const std::vector<double>& point_times) {
  if (world_points.size() != point_times.size())
    throw std::invalid_argument("TemporalMomentGrid: points and times differ in size");
  if (!std::isfinite(frame_time) ||
      (!impl_->frames.empty() && frame_time < impl_->frames.back().time))
    throw std::invalid_argument("TemporalMomentGrid: frame times must be finite, non-decreasing");
  Frame& f = impl_->frames.emplace_back();
  f.id = impl_->next_id++;
  f.time = frame_time;
  const double size = config_.cell_size;
  // The frame's share of each cell is accumulated in `pending`, in the order the cells are first
  // touched, and filed into the cells afterwards: a point costs a lookup in `recent` (L1) instead
  // of three cache misses (index, cell, its shares) in a grid of megabytes.
  std::vector<Pending>& pending = impl_->pending;
  pending.clear();
  RecentKeys<1024> recent;  // key -> index in `pending`
  for (size_t i = 0; i < world_points.size(); ++i) {
    if (!std::isfinite(point_times[i])) continue;
    const std::optional<VoxelKey> key = voxelKeyOf(world_points[i], impl_->inverse_cell);
    if (!key) continue;
    uint32_t at = recent.find(*key);
    if (at == RecentKeys<1024>::kNone) {
      uint32_t slot;
      if (const auto it = impl_->index.find(*key); it != impl_->index.end()) {
        slot = it->second;
      } else {
        if (impl_->free_cells.empty()) {
          slot = static_cast<uint32_t>(impl_->cells.size());
          impl_->cells.emplace_back();
        } else {
          slot = impl_->free_cells.back();
          impl_->free_cells.pop_back();
        }
        impl_->cells[slot].key = *key;
        impl_->index.emplace(*key, slot);
      }
      Cell& cell = impl_->cells[slot];
      if (cell.pending_frame != f.id) {  // first point of this frame in the cell
        cell.pending_frame = f.id;
        cell.pending_index = static_cast<uint32_t>(pending.size());
        pending.push_back(Pending{slot, Moments{}});
      }
      at = cell.pending_index;
      recent.put(*key, at);
    }
    const Eigen::Vector3d centre = (Eigen::Vector3d(key->x, key->y, key->z).array() + 0.5) * size;
    Eigen::Vector4d v;
    v.head<3>() = world_points[i] - centre;
    v(3) = point_times[i] - frame_time;
    Moments& m = pending[at].moments;
    m.count += 1;
    m.sum += v;
    m.outer.noalias() += v * v.transpose();
    ++f.points;
  }
  f.shares.reserve(pending.size());
  for (const Pending& p : pending) {
    Cell& cell = impl_->cells[p.slot];
    cell.shares.push_back(ShareRef{f.id, static_cast<uint32_t>(f.shares.size())});
    f.shares.push_back(FrameShare{p.slot, p.moments});
    if (cell.live() == 1 || frame_time - cell.ref_time > kRebaseSeconds) {
      impl_->rebuild(cell);
      continue;
    }
    cell.all.add(p.moments, shiftOf(frame_time, cell.ref_time), 1.0);
    cell.frame_bits |= frameBit(f.id);
  }
  impl_->points += f.points;
}

void TemporalMomentGrid::popOldestFrame() {
  const Frame& f = impl_->frames.front();
  // Fewer than 64 frames live: no other share of a cell has the oldest frame's bit, so clearing
  // it is exact; with more, the bits alias and are gathered again from the live shares.
  const bool unaliased = impl_->frames.back().id - f.id < 64;
  for (const FrameShare& share : f.shares) {
    Cell& cell = impl_->cells[share.slot];
    if (cell.empty() || cell.oldest().frame_id != f.id) continue;
    if (cell.live() == 1) {  // its last share: free the cell
      impl_->index.erase(cell.key);
      cell.clear();
      impl_->free_cells.push_back(share.slot);
      continue;
    }
    cell.all.add(share.moments, shiftOf(f.time, cell.ref_time), -1.0);
    cell.popOldest();
    if (unaliased) {
      cell.frame_bits &= ~frameBit(f.id);
      continue;
    }
    cell.frame_bits = 0;
    for (size_t i = cell.first; i < cell.shares.size(); ++i)
      cell.frame_bits |= frameBit(cell.shares[i].frame_id);
  }
  impl_->points -= f.points;
  impl_->frames.pop_front();
}

void TemporalMomentGrid::expire(double now) {
  const double oldest_kept = now - config_.window_seconds;
  while (!impl_->frames.empty() && impl_->frames.front().time < oldest_kept) popOldestFrame();
}

// The moments of the block around q: whole cells' aggregates, or with `per_frame` the shares
// frame by frame that keep(frame, share, shift of the share's origin from q) accepts.
template <class Keep>
NeighbourhoodMoments TemporalMomentGrid::gather(const Eigen::Vector3d& q, double query_time,
                                                double time_scale, bool per_frame,
                                                const Keep& keep) const {
  NeighbourhoodMoments out;
  out.origin = q;
  out.query_time = query_time;
  const std::optional<GridCell> base = cellOf(q);
  if (!base) return out;
  const double size = config_.cell_size;
  Moments total;
  uint64_t bits = 0;
  for (int32_t dx = 0; dx <= 1; ++dx)
    for (int32_t dy = 0; dy <= 1; ++dy)
      for (int32_t dz = 0; dz <= 1; ++dz) {
        const VoxelKey k{base->x + dx, base->y + dy, base->z + dz};
        const auto it = impl_->index.find(k);
        if (it == impl_->index.end()) continue;
        const Cell& c = impl_->cells[it->second];
        Eigen::Vector4d shift;
        shift.head<3>() = (Eigen::Vector3d(k.x, k.y, k.z).array() + 0.5) * size - q.array();
        if (!per_frame) {
          shift(3) = c.ref_time - query_time;
          total.add(c.all, shift, 1.0);
          bits |= c.frame_bits;
          continue;
        }
        for (size_t i = c.first; i < c.shares.size(); ++i) {
          const Frame& f = impl_->frameOf(c.shares[i]);
          const Moments& m = f.shares[c.shares[i].index].moments;
          shift(3) = f.time - query_time;
          if (!keep(f.time, m, shift)) continue;
          total.add(m, shift, 1.0);
          bits |= frameBit(f.id);
        }
      }
  const Eigen::Vector4d scale(1, 1, 1, time_scale);
  out.sum = total.sum.cwiseProduct(scale);
  out.sum_outer = scale.asDiagonal() * total.outer * scale.asDiagonal();
  out.neighbours = static_cast<int>(std::lround(total.count));
  out.frames = static_cast<int>(std::bitset<64>(bits).count());
  return out;
}

NeighbourhoodMoments TemporalMomentGrid::moments(const Eigen::Vector3d& q, double query_time,
                                                 double time_scale, double since) const {
  const bool all_frames = !(since > -std::numeric_limits<double>::infinity());
  return gather(q, query_time, time_scale, !all_frames,
                [since](double frame_time, const Moments&, const Eigen::Vector4d&) {
                  return frame_time >= since;
                });
}

NeighbourhoodMoments TemporalMomentGrid::momentsOnSurface(const Eigen::Vector3d& q,
                                                          double query_time, double time_scale,
                                                          const Eigen::Vector3d& normal,
                                                          double tolerance) const {
  const double tolerance2 = tolerance * tolerance;
  return gather(q, query_time, time_scale, true,
                [&](double, const Moments& m, const Eigen::Vector4d& shift) {
                  // Mean squared distance of the share's points from the plane through q:
                  // (n.v + a)^2 summed over the points v (about the share's origin), a = n.shift.
                  const double a = normal.dot(shift.head<3>());
                  const double nsn = normal.dot(m.outer.topLeftCorner<3, 3>() * normal);
                  const double ns = normal.dot(m.sum.head<3>());
                  return nsn + 2 * a * ns + m.count * a * a <= tolerance2 * m.count;
                });
}

size_t TemporalMomentGrid::pointCount() const { return impl_->points; }
size_t TemporalMomentGrid::frameCount() const { return impl_->frames.size(); }
size_t TemporalMomentGrid::cellCount() const { return impl_->index.size(); }

size_t TemporalMomentGrid::memoryBytes() const {
  const Impl& m = *impl_;
  // A robin_map bucket: the value and its distance from the ideal bucket, padded.
  size_t bytes = m.index.bucket_count() * (sizeof(std::pair<VoxelKey, uint32_t>) + 4);
  bytes += m.cells.capacity() * sizeof(Cell) + m.free_cells.capacity() * sizeof(uint32_t);
  for (const Cell& c : m.cells) bytes += c.shares.capacity() * sizeof(ShareRef);
  bytes += m.frames.size() * sizeof(Frame) + m.pending.capacity() * sizeof(Pending);
  for (const Frame& f : m.frames) bytes += f.shares.capacity() * sizeof(FrameShare);
  return bytes;
}

}  // namespace stlio
