#pragma once
// The octree of one root voxel: nodes collect points until they can be fitted, become planes,
// split into octants when not planar, and freeze once a leaf holds max_points_per_plane points.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "stlio/core/voxel_map.hpp"
#include "voxel_map_moments.hpp"

namespace stlio::voxel_map_detail {

struct TreeParams {
  double voxel_size = 1;
  int max_layer = 0;
  int min_points = 3;  // at least 3: fewer cannot define a plane
  double planarity_threshold = 0;
  int max_points = 1;
  int confirm_scans = 3;      // a leaf with points from fewer scans is unconfirmed
  uint32_t forget_after = 0;  // inserts without a point after which it is dropped; 0 = never
};

enum class ForgetResult {
  kUnchanged,
  kChanged,  // nodes or waiting points were dropped; finishBatch() refreshes the planes
  kEmpty,    // nothing is left worth keeping: the caller drops the whole voxel
};

// A point as a node keeps it for a later split: relative to the root voxel's corner, in float
// (40 bytes with its batch, instead of 96; well below a micrometre inside a voxel of a few metres).
// Every node accumulates its moments from this rounded copy, so a node's fit is the same whether
// its points arrived directly or were pushed down from a parent that split.
struct StoredPoint {
  Eigen::Vector3f local;
  Eigen::Matrix<float, 6, 1> cov;  // packed upper triangle
  uint32_t batch = 0;              // the insert() it came with
};

enum class NodeState : uint8_t {
  kAccumulating,  // fewer than min_points: not fitted yet
  kPlane,         // fitted and planar
  kNonPlanar,     // fitted, not planar, at max_layer (cannot split)
  kSplit,         // not planar: its points live in its children
};

struct Node {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // of the node's cube, relative to the root
  int layer = 0;
  NodeState state = NodeState::kAccumulating;
  bool frozen = false;         // a leaf that reached max_points: ignores further points
  bool refit_pending = false;  // queued for the refit at the end of the insert batch
  int fitted_points = 0;       // points in the last fit
  uint32_t last_batch = 0;     // the latest insert() that gave the node a point
  int32_t scans = 0;           // distinct insert() calls that gave it its points
  // Per octant: the child's index, or -1 - k when it has no node yet and k of its points wait in
  // this (split) node's `points` (fewer than min_points: see addToNode).
  std::array<int32_t, 8> children{-1, -1, -1, -1, -1, -1, -1, -1};
  PlaneMoments moments;
  // A leaf's, for a possible split (see kEstablishedPlanePoints); a split node's: the points of
  // its octants without a node yet.
  std::vector<StoredPoint> points;
  Plane plane;  // when state == kPlane; centre in world coordinates
};

// What match() reads of a plane leaf, contiguous per root voxel: the residual variance
// J C J^T with J = [(p - c)^T, -n^T] expands to
//   (p - c)^T C_nn (p - c) - 2 (p - c) . (C_nc n) + n^T C_cc n,
// so the first few numbers replace the 6x6 covariance in the hot loop. The full plane follows,
// for the match's result: copying it from here avoids a detour through the octree's nodes.
struct MatchPlane {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double radius2 = 0;                               // Plane::radius^2
  double center_var = 0;                            // n^T C_cc n
  Vector6d normal_cov = Vector6d::Zero();           // C_nn, packed
  Eigen::Vector3d cross = Eigen::Vector3d::Zero();  // C_nc n
  Plane plane;
};

class VoxelTree {
 public:
  VoxelTree() = default;
  VoxelTree(const Eigen::Vector3d& origin, double voxel_size);

  // Routes one world point to its leaf. A node reaching min_points is fitted at once (the outcome
  // decides where the next points go); refits of planes and non-planar leaves wait for
  // finishBatch, so a node is refitted at most once per batch however many points it received,
  // and only once its point count has grown by kRefitGrowth since its last fit.
  // `batch` tells insert() calls apart: a plane counts the scans that gave it points.
  void add(const Eigen::Vector3d& point, const Eigen::Matrix3d& cov, const TreeParams& params,
           uint32_t batch);
  // Runs the queued refits and refreshes the list of plane leaves; true if it was rebuilt (its
  // storage may have moved).
  bool finishBatch(const TreeParams& params);

  // Drops what only a passing object left: leaves (and an octant's waiting points) with points
  // from fewer than confirm_scans scans and none for more than forget_after inserts; a split
  // node left with nothing below it becomes an empty node, dropped in turn at the next call.
  // `epoch` is the current insert. Frozen leaves are kept.
  ForgetResult forgetUnconfirmed(uint32_t epoch, const TreeParams& params);
  bool empty() const { return nodes_.empty(); }  // a default-constructed (freed) tree

  // Plane leaves in node order (deterministic), valid until the next add().
  const std::vector<MatchPlane>& planes() const { return planes_; }
  size_t nodeCount() const { return nodes_.size() - free_nodes_.size(); }
  size_t memoryBytes() const;  // heap held by the tree (capacities, not sizes)
  // Asks the CPU to start loading the root node, which the next add() will need: a batch visits
  // thousands of trees once each, each a cache miss per line of its ~1 KB root node otherwise.
  void prefetch() const {
    if (nodes_.empty()) return;
    const char* p = reinterpret_cast<const char*>(nodes_.data());
    for (size_t offset = 0; offset < sizeof(Node); offset += 64) __builtin_prefetch(p + offset);
  }

 private:
  void addToNode(int32_t index, const StoredPoint& point, const TreeParams& params);
  static int octantOf(const Node& parent, const Eigen::Vector3f& local);
  int32_t makeChild(int32_t index, int octant);
  void classify(int32_t index, const TreeParams& params);
  void split(int32_t index, const TreeParams& params);
  bool forgetBelow(int32_t index, uint32_t epoch, const TreeParams& params, bool& changed);
  void freeNode(int32_t index);

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // world position of the voxel's min corner
  double voxel_size_ = 1;
  std::vector<Node> nodes_;          // nodes_[0] is the root voxel itself; children are appended
  std::vector<int32_t> free_nodes_;  // slots of dropped nodes, reused last-freed first
  std::vector<int32_t> pending_;
  std::vector<MatchPlane> planes_;
  bool planes_stale_ = false;  // a node was (re)classified since planes_ was built
};

}  // namespace stlio::voxel_map_detail
