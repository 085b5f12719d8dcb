#pragma once
// A uniform hash grid over a point set for exact fixed-radius "any neighbour?" queries: the cell
// edge is the query radius, so every point within the radius lies in the 27 cells around the query.
#include <tsl/robin_map.h>
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace stlio::eval {

struct CellKey {
  int64_t x = 0, y = 0, z = 0;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct CellKeyHash {
  size_t operator()(const CellKey& k) const;
};

class PointHashGrid {
 public:
  // radius > 0 and finite (std::invalid_argument otherwise). Non-finite points are ignored.
  PointHashGrid(const std::vector<Eigen::Vector3f>& points, double radius);

  // True when some point lies within `radius` (inclusive) of q.
  bool hasPointWithin(const Eigen::Vector3f& q) const;
  size_t size() const { return points_.size(); }

 private:
  struct Range {
    uint32_t begin = 0;
    uint32_t end = 0;
  };
  CellKey keyOf(const Eigen::Vector3d& p) const;

  double radius_;
  std::vector<Eigen::Vector3f> points_;  // sorted by cell
  tsl::robin_map<CellKey, Range, CellKeyHash> cells_;
};

}  // namespace stlio::eval
