#include "voxel_map_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

namespace stlio::voxel_map_detail {
namespace {

// Frees a node's points, capacity included: they were only kept for a split that can no longer
// happen, and they dominate the map's memory.
void releasePoints(Node& node) { std::vector<StoredPoint>().swap(node.points); }

// A plane confirmed by a fit over this many points stops keeping its history. Points are only
// kept to be pushed down if later points make the node non-planar; that mostly happens early
// (the first points of a corner voxel all came from one face), so a young plane keeps all of
// them, while an established one keeps only those since its last refit: a split then starts
// from the latest batch (VoxelMap keeps none). This bounds the memory of a plane node and the
// cost of copying points as they arrive.
constexpr int kEstablishedPlanePoints = 50;

// A leaf is refitted when its point count has grown by this fraction since its last fit: every
// batch while it is young, every few batches once a new batch can barely move its estimate
// (VoxelMap refits every 5 new points). In a steady map most voxels receive a few points per
// scan, so this skips most refits.
constexpr int kRefitGrowthInverse = 16;  // 1/16 = 6 %

// Nodes a tree's storage grows by when full (see makeChild).
constexpr size_t kNodeGrowth = 4;

// An established plane refits once it holds this many points since its last refit, even before
// its count has grown by 1/kRefitGrowthInverse: the points kept for a split then stay below
// 1.3 KB per plane. Without it a plane's history grew with its count (62 points at 1000), and
// the long-term map's memory kept growing as its planes filled over half an hour.
constexpr size_t kMaxHistory = 32;

int establishedPoints(const TreeParams& params) {
  return std::max(kEstablishedPlanePoints, 2 * params.min_points);
}

// Drops an established plane's points. The buffer keeps its capacity when that is about what
// the points until the next refit will need (kRefitGrowthInverse), else it is freed: a plane
// established at 50 points had grown it to 64, and kept 2.5 KB that way for good (a third of the
// long-term map's memory after ten minutes of a street).
void forgetHistory(Node& node) {
  const size_t until_refit =
      std::min(static_cast<size_t>(node.moments.count()) / kRefitGrowthInverse, kMaxHistory) + 4;
  if (node.points.capacity() > 2 * until_refit) {
    releasePoints(node);
  } else {
    node.points.clear();
  }
}

}  // namespace

VoxelTree::VoxelTree(const Eigen::Vector3d& origin, double voxel_size)
    : origin_(origin), voxel_size_(voxel_size) {
  nodes_.emplace_back();
  nodes_[0].center = Eigen::Vector3d::Constant(voxel_size / 2);
}

void VoxelTree::add(const Eigen::Vector3d& point, const Eigen::Matrix3d& cov,
                    const TreeParams& params, uint32_t batch) {
  StoredPoint stored;
  stored.local = (point - origin_).cast<float>();
  stored.cov = packSymmetric(cov).cast<float>();
  stored.batch = batch;
  addToNode(0, stored, params);
}

void VoxelTree::addToNode(int32_t index, const StoredPoint& point, const TreeParams& params) {
  while (nodes_[index].state == NodeState::kSplit) {
    const int octant = octantOf(nodes_[index], point.local);
    const int32_t child = nodes_[index].children[octant];
    if (child >= 0) {
      index = child;
      continue;
    }
    // An octant without a node: its points wait in the split node until they are enough for a
    // fit (a node is 1 KB; most octants stray points open never get that many).
    const int32_t waiting = -1 - child;
    if (waiting + 1 < params.min_points) {
      nodes_[index].points.push_back(point);
      nodes_[index].children[octant] = -1 - (waiting + 1);
      return;
    }
    // Enough: the child gets the waiting points in their order, then this one, exactly as if it
    // had existed from the first (same moments, scan count and fit).
    std::vector<StoredPoint> earlier;
    std::vector<StoredPoint>& parked = nodes_[index].points;
    const Node& parent = nodes_[index];
    auto keep = parked.begin();
    for (auto it = parked.begin(); it != parked.end(); ++it) {
      if (octantOf(parent, it->local) == octant)
        earlier.push_back(*it);
      else
        *keep++ = *it;
    }
    parked.erase(keep, parked.end());
    const int32_t made = makeChild(index, octant);
    for (const StoredPoint& p : earlier) addToNode(made, p, params);
    index = made;
  }
  Node& node = nodes_[index];
  if (node.frozen) return;
  // Points arrive batch by batch (a split pushes them down in arrival order too), so a change
  // of batch is a new scan.
  if (node.scans == 0 || node.last_batch != point.batch) {
    node.last_batch = point.batch;
    ++node.scans;
  }
  node.moments.add(point.local.cast<double>(), point.cov.cast<double>());
  if (node.state == NodeState::kAccumulating) {
    node.points.push_back(point);
    if (node.moments.count() >= params.min_points) classify(index, params);
    return;
  }
  // A plane above max_layer keeps its recent points: a later refit may find it no longer planar
  // (a second surface entered the voxel), and then they are pushed down to the children.
  if (node.state == NodeState::kPlane && node.layer < params.max_layer) {
    node.points.push_back(point);
  }
  if (node.moments.count() >= params.max_points) {
    classify(index, params);  // the final fit; may still split
    Node& leaf = nodes_[index];
    if (leaf.state != NodeState::kSplit) {
      leaf.frozen = true;
      releasePoints(leaf);
    }
    return;
  }
  const int count = node.moments.count();
  const bool long_history = node.state == NodeState::kPlane &&
                            node.fitted_points >= establishedPoints(params) &&
                            node.points.size() >= kMaxHistory;
  if (!node.refit_pending &&
      ((count - node.fitted_points) * kRefitGrowthInverse >= count || long_history)) {
    node.refit_pending = true;
    pending_.push_back(index);
  }
}

int VoxelTree::octantOf(const Node& parent, const Eigen::Vector3f& local) {
  int octant = 0;
  for (int a = 0; a < 3; ++a) {
    if (static_cast<double>(local(a)) >= parent.center(a)) octant |= 1 << a;
  }
  return octant;
}

int32_t VoxelTree::makeChild(int32_t index, int octant) {
  const Node& parent = nodes_[index];
  // A child's centre is a quarter of its parent's edge away from the parent's centre.
  const double offset = std::ldexp(voxel_size_, -(parent.layer + 2));
  Node child;
  child.layer = parent.layer + 1;
  for (int a = 0; a < 3; ++a) {
    child.center(a) = parent.center(a) + ((octant >> a) & 1 ? offset : -offset);
  }
  if (!free_nodes_.empty()) {
    const int32_t reused = free_nodes_.back();
    free_nodes_.pop_back();
    nodes_[index].children[octant] = reused;
    nodes_[reused] = std::move(child);
    return reused;
  }
  const auto child_index = static_cast<int32_t>(nodes_.size());
  nodes_[index].children[octant] = child_index;
  // Grown a few nodes at a time, not doubled: a node is 1 KB, and doubling left a split voxel
  // with a third of its nodes' room unused (25 MB over the map after ten minutes of a street).
  if (nodes_.size() == nodes_.capacity()) nodes_.reserve(nodes_.size() + kNodeGrowth);
  nodes_.push_back(std::move(child));  // invalidates `parent`
  return child_index;
}

void VoxelTree::classify(int32_t index, const TreeParams& params) {
  planes_stale_ = true;
  Node& node = nodes_[index];
  node.refit_pending = false;
  node.fitted_points = node.moments.count();
  std::optional<Plane> fit = node.moments.fit(params.planarity_threshold);
  if (fit) {
    node.state = NodeState::kPlane;
    node.plane = *fit;
    node.plane.center += origin_;
    node.plane.scans = node.scans;
    if (node.layer >= params.max_layer) {
      releasePoints(node);
    } else {
      if (node.moments.count() >= establishedPoints(params)) forgetHistory(node);
    }
    return;
  }
  if (node.layer < params.max_layer) {
    split(index, params);
    return;
  }
  node.state = NodeState::kNonPlanar;
  releasePoints(node);
}

void VoxelTree::split(int32_t index, const TreeParams& params) {
  std::vector<StoredPoint> points;
  points.swap(nodes_[index].points);
  nodes_[index].state = NodeState::kSplit;
  nodes_[index].moments = PlaneMoments();
  nodes_[index].scans = 0;
  // In arrival order, so each child sees its points in the order it would have seen them.
  for (const StoredPoint& p : points) addToNode(index, p, params);
}

bool VoxelTree::finishBatch(const TreeParams& params) {
  // By index: a refit that splits a node pushes its points down and may queue new children.
  for (size_t i = 0; i < pending_.size(); ++i) {
    const int32_t index = pending_[i];
    if (nodes_[index].refit_pending) classify(index, params);
  }
  pending_.clear();
  // Without a (re)classification the leaves' planes are as they were.
  if (!planes_stale_) return false;
  planes_stale_ = false;
  planes_.clear();
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].state != NodeState::kPlane) continue;
    const Plane& plane = nodes_[i].plane;
    MatchPlane m;
    m.center = plane.center;
    m.normal = plane.normal;
    m.normal_cov = packSymmetric(plane.cov.topLeftCorner<3, 3>());
    m.cross = plane.cov.topRightCorner<3, 3>() * plane.normal;
    m.center_var = plane.normal.dot(plane.cov.bottomRightCorner<3, 3>() * plane.normal);
    m.radius2 = plane.radius * plane.radius;
    m.plane = plane;
    planes_.push_back(m);
  }
  return true;
}

ForgetResult VoxelTree::forgetUnconfirmed(uint32_t epoch, const TreeParams& params) {
  if (params.forget_after == 0 || nodes_.empty()) return ForgetResult::kUnchanged;
  bool changed = false;
  if (forgetBelow(0, epoch, params, changed)) return ForgetResult::kEmpty;
  return changed ? ForgetResult::kChanged : ForgetResult::kUnchanged;
}

// Depth first (a reused slot may lie before its parent). True when the node at `index` holds
// nothing worth keeping: the caller frees it.
bool VoxelTree::forgetBelow(int32_t index, uint32_t epoch, const TreeParams& params,
                            bool& changed) {
  const auto stale = [&](uint32_t batch) { return epoch - batch > params.forget_after; };
  {
    const Node& node = nodes_[index];
    if (node.state != NodeState::kSplit)
      return !node.frozen && node.scans < params.confirm_scans && stale(node.last_batch);
  }
  bool empty = true;
  for (int o = 0; o < 8; ++o) {
    const int32_t child = nodes_[index].children[o];
    if (child < 0) continue;
    if (forgetBelow(child, epoch, params, changed)) {
      if (nodes_[child].state == NodeState::kPlane) planes_stale_ = true;
      freeNode(child);
      nodes_[index].children[o] = -1;
      changed = true;
    } else {
      empty = false;
    }
  }
  Node& node = nodes_[index];  // no node is added here: the reference stays valid
  if (!node.points.empty()) {
    // The waiting points of octants without a node: each was a scan's only visit there.
    const size_t before = node.points.size();
    node.points.erase(std::remove_if(node.points.begin(), node.points.end(),
                                     [&](const StoredPoint& p) { return stale(p.batch); }),
                      node.points.end());
    if (node.points.size() != before) {
      changed = true;
      std::array<int32_t, 8> waiting{};
      for (const StoredPoint& p : node.points) ++waiting[octantOf(node, p.local)];
      for (int o = 0; o < 8; ++o)
        if (node.children[o] < 0) node.children[o] = -1 - waiting[o];
    }
    if (!node.points.empty()) empty = false;
  }
  if (!empty) return false;
  // Nothing below: an empty node again (its moments were reset when it split).
  node.state = NodeState::kAccumulating;
  node.scans = 0;
  node.fitted_points = 0;
  node.moments = PlaneMoments();
  releasePoints(node);
  changed = true;
  return true;
}

void VoxelTree::freeNode(int32_t index) {
  Node& node = nodes_[index];
  releasePoints(node);
  node = Node();
  free_nodes_.push_back(index);
}

size_t VoxelTree::memoryBytes() const {
  size_t bytes = nodes_.capacity() * sizeof(Node) + pending_.capacity() * sizeof(int32_t) +
                 planes_.capacity() * sizeof(MatchPlane) + free_nodes_.capacity() * sizeof(int32_t);
  for (const Node& n : nodes_) bytes += n.points.capacity() * sizeof(StoredPoint);
  return bytes;
}

}  // namespace stlio::voxel_map_detail
