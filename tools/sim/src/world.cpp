#include "stlio/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "stlio/sim/trajectory.hpp"

namespace stlio::sim {

ObjectSnapshot::ObjectSnapshot(const std::vector<MovingObject>& objects, const Trajectory& sensor,
                               double t0, double t1)
    : t0_(t0), step_(0.5e-3) {
  samples_ = static_cast<size_t>(std::ceil((t1 - t0) / step_)) + 2;
  track_.resize(objects.size() * samples_);
  swept_.resize(objects.size());
  for (size_t o = 0; o < objects.size(); ++o) {
    const double r = objects[o].boundingRadius();
    double previous_yaw = 0;
    for (size_t k = 0; k < samples_; ++k) {
      Eigen::Vector3d p;
      double yaw;
      objects[o].pose(t0 + k * step_, sensor, &p, &yaw);
      if (k > 0) yaw = previous_yaw + std::remainder(yaw - previous_yaw, 2 * M_PI);
      previous_yaw = yaw;
      track_[o * samples_ + k] = Eigen::Vector4d(p.x(), p.y(), p.z(), yaw);
      swept_[o].extend(Aabb{p - Eigen::Vector3d::Constant(r), p + Eigen::Vector3d::Constant(r)});
    }
  }
}

void ObjectSnapshot::pose(size_t object, double t, Eigen::Vector3d* position, double* yaw) const {
  const double x = std::clamp((t - t0_) / step_, 0.0, static_cast<double>(samples_ - 1));
  const size_t k = std::min(static_cast<size_t>(x), samples_ - 2);
  const double f = x - k;
  const Eigen::Vector4d v =
      (1 - f) * track_[object * samples_ + k] + f * track_[object * samples_ + k + 1];
  *position = v.head<3>();
  *yaw = v.w();
}

World::World(std::optional<GroundPlane> ground, std::vector<StaticPrimitive> statics,
             std::vector<MovingObject> objects)
    : ground_(ground), statics_(std::move(statics)), objects_(std::move(objects)) {
  order_.resize(statics_.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!statics_.empty()) build(0, static_cast<int>(statics_.size()));
}

int World::build(int first, int count) {
  Node node;
  Aabb centres;
  for (int i = first; i < first + count; ++i) {
    node.bounds.extend(statics_[order_[i]].bounds());
    centres.extend(statics_[order_[i]].bounds().center());
  }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (count <= 2) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split along the widest spread of centres.
  Eigen::Index axis;
  (centres.max - centres.min).maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) {
                     return statics_[a].bounds().center()[axis] <
                            statics_[b].bounds().center()[axis];
                   });
  const int left = build(first, mid - first);
  const int right = build(mid, first + count - mid);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

std::optional<WorldHit> World::cast(const Ray& ray, double max_range, double t,
                                    const ObjectSnapshot& snapshot) const {
  std::optional<WorldHit> best;
  double limit = max_range;
  auto take = [&](const std::optional<SurfaceHit>& h, float reflectivity, uint16_t id) {
    if (h && h->range < limit) {
      limit = h->range;
      best = WorldHit{h->range, h->normal, reflectivity, id};
    }
  };
  if (ground_) take(ground_->intersect(ray), 0.25f, 0);
  const Eigen::Vector3d inv = ray.direction.cwiseInverse();
  if (!nodes_.empty()) {
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!node.bounds.hit(ray, inv, limit)) continue;
      if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const StaticPrimitive& p = statics_[order_[i]];
          take(p.intersect(ray), p.reflectivity, 0);
        }
      } else {
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
  }
  for (size_t o = 0; o < objects_.size(); ++o) {
    if (!snapshot.sweptBounds(o).hit(ray, inv, limit)) continue;
    Eigen::Vector3d position;
    double yaw;
    snapshot.pose(o, t, &position, &yaw);
    take(objects_[o].intersect(ray, position, yaw), objects_[o].reflectivity, objects_[o].id);
  }
  return best;
}

double World::staticDistance(const Eigen::Vector3d& p) const {
  double d = ground_ ? ground_->distance(p) : 1e300;
  for (const StaticPrimitive& s : statics_) d = std::min(d, s.distance(p));
  return d;
}

}  // namespace stlio::sim
