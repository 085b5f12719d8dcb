#include "stlio/core/voxel_downsample.hpp"

#include <tbb/parallel_invoke.h>
#include <tsl/robin_map.h>

#include "voxel_key.hpp"

namespace stlio {
namespace {

struct Cell {
  uint32_t slot;      // index into the part's kept list
  double best_dist2;  // of the kept point to the voxel centre
};
using CellTable = tsl::robin_map<VoxelKey, Cell, VoxelKeyHash>;

// Below this many points one core does it all: the second part and the merge cost more than
// they save.
constexpr size_t kParallelFrom = 8192;

}  // namespace

// The points are downsampled in two parts at once, [0, h) and [h, n), each into a table of its
// own, then the second part is merged into the first. Exactly what one pass in input order
// gives: the first part's voxels come first, in its order; a voxel of the second part already in
// the first keeps the first part's slot (a point of the second part replaces its point only when
// strictly nearer the centre: ties keep the earlier point); the second part's new voxels follow
// in its order.
struct VoxelDownsampler::Table {
  CellTable cells[2];
  std::vector<uint32_t> kept_second;     // the second part's kept list
  std::vector<uint32_t> slot_of_second;  // the second part's slot -> final slot
  bool split = false;                    // the last run used both parts
  double voxel = 0;
  size_t kept = 0;
};

VoxelDownsampler::VoxelDownsampler() : table_(std::make_unique<Table>()) {}
VoxelDownsampler::~VoxelDownsampler() = default;
VoxelDownsampler::VoxelDownsampler(VoxelDownsampler&&) noexcept = default;
VoxelDownsampler& VoxelDownsampler::operator=(VoxelDownsampler&&) noexcept = default;

namespace {

// One pass over points [from, to): the nearest point to its voxel's centre per voxel, voxels in
// first-seen order; represented_by[i] is the slot in `kept`.
void downsamplePart(const std::vector<Eigen::Vector3d>& points, double voxel,
                    const std::vector<uint8_t>* mask, uint32_t from, uint32_t to, CellTable& cells,
                    std::vector<uint32_t>& kept, std::vector<int32_t>& represented_by) {
  cells.clear();  // keeps the buckets
  kept.clear();
  const double inv = 1.0 / voxel;
  for (uint32_t i = from; i < to; ++i) {
    if (mask && !(*mask)[i]) continue;
    const std::optional<VoxelKey> key = voxelKeyOf(points[i], inv);
    if (!key) continue;
    const Eigen::Vector3d centre = (Eigen::Vector3d(key->x, key->y, key->z).array() + 0.5) * voxel;
    const double d2 = (points[i] - centre).squaredNorm();
    const auto [it, fresh] = cells.try_emplace(*key, Cell{uint32_t(kept.size()), d2});
    if (fresh) {
      represented_by[i] = static_cast<int32_t>(kept.size());
      kept.push_back(i);
      continue;
    }
    represented_by[i] = static_cast<int32_t>(it->second.slot);
    if (d2 < it->second.best_dist2) {  // strict: ties keep the earlier point (deterministic)
      it.value().best_dist2 = d2;
      kept[it->second.slot] = i;
    }
  }
}

}  // namespace

Downsampled VoxelDownsampler::run(const std::vector<Eigen::Vector3d>& points, double voxel,
                                  const std::vector<uint8_t>* mask) {
  Downsampled out;
  out.represented_by.assign(points.size(), -1);
  const auto n = static_cast<uint32_t>(points.size());
  Table& t = *table_;
  t.voxel = voxel;
  t.split = n >= kParallelFrom;
  if (!t.split) {
    downsamplePart(points, voxel, mask, 0, n, t.cells[0], out.kept, out.represented_by);
    t.kept = out.kept.size();
    return out;
  }
  const uint32_t half = n / 2;
  tbb::parallel_invoke(
      [&] {
        downsamplePart(points, voxel, mask, 0, half, t.cells[0], out.kept, out.represented_by);
      },
      [&] {
        downsamplePart(points, voxel, mask, half, n, t.cells[1], t.kept_second, out.represented_by);
      });
  // The second part's voxels into the first's list, in the second part's order.
  t.slot_of_second.resize(t.kept_second.size());
  for (const auto& [key, cell] : t.cells[1]) {
    const auto first = t.cells[0].find(key);
    if (first == t.cells[0].end()) {
      t.slot_of_second[cell.slot] = UINT32_MAX;  // new: numbered below, in order
      continue;
    }
    t.slot_of_second[cell.slot] = first->second.slot;
    if (cell.best_dist2 < first->second.best_dist2)
      out.kept[first->second.slot] = t.kept_second[cell.slot];
  }
  for (size_t s = 0; s < t.kept_second.size(); ++s) {
    if (t.slot_of_second[s] != UINT32_MAX) continue;
    t.slot_of_second[s] = static_cast<uint32_t>(out.kept.size());
    out.kept.push_back(t.kept_second[s]);
  }
  for (uint32_t i = half; i < n; ++i) {
    int32_t& r = out.represented_by[i];
    if (r >= 0) r = static_cast<int32_t>(t.slot_of_second[static_cast<size_t>(r)]);
  }
  t.kept = out.kept.size();
  return out;
}

int32_t VoxelDownsampler::keptAt(int32_t x, int32_t y, int32_t z) const {
  const Table& t = *table_;
  const VoxelKey key{x, y, z};
  if (const auto it = t.cells[0].find(key); it != t.cells[0].end())
    return static_cast<int32_t>(it->second.slot);
  if (!t.split) return -1;
  const auto it = t.cells[1].find(key);
  return it == t.cells[1].end() ? -1 : static_cast<int32_t>(t.slot_of_second[it->second.slot]);
}

double VoxelDownsampler::lastVoxel() const { return table_->voxel; }
size_t VoxelDownsampler::lastKept() const { return table_->kept; }

Downsampled voxelDownsample(const std::vector<Eigen::Vector3d>& points, double voxel,
                            const std::vector<uint8_t>* mask) {
  return VoxelDownsampler().run(points, voxel, mask);
}

}  // namespace stlio
