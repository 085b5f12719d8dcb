#include "stlio/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace stlio::eval {
namespace {

void requireOrdered(const Trajectory& poses, const char* what) {
  for (size_t i = 1; i < poses.size(); ++i) {
    if (poses[i].time < poses[i - 1].time) {
      throw std::invalid_argument(std::string(what) + " times decrease at pose " +
                                  std::to_string(i) + " (" + std::to_string(poses[i - 1].time) +
                                  " s then " + std::to_string(poses[i].time) + " s)");
    }
  }
}

// Index of the pose of `poses` nearest in time to t (first on a tie), poses non-empty and sorted.
size_t nearestIndex(const Trajectory& poses, double t) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const Pose& p, double value) { return p.time < value; });
  if (it == poses.begin()) return 0;
  const size_t after = static_cast<size_t>(it - poses.begin());
  if (it == poses.end()) return after - 1;
  // The earliest pose with the preceding time value: ties go to the first index, like argmin.
  size_t before = after - 1;
  while (before > 0 && poses[before - 1].time == poses[before].time) --before;
  return std::abs(poses[before].time - t) <= std::abs(poses[after].time - t) ? before : after;
}

struct Candidate {
  size_t walked = 0;
  size_t partner = 0;
  double dt = 0.0;
};

}  // namespace

std::vector<PosePair> associateByTime(const Trajectory& gt, const Trajectory& est, double max_dt) {
  if (!(max_dt >= 0.0)) throw std::invalid_argument("max_dt must be >= 0");
  requireOrdered(gt, "ground-truth");
  requireOrdered(est, "estimated");
  if (gt.empty() || est.empty()) return {};

  // evo walks the shorter trajectory; on equal sizes the estimate.
  const bool walk_gt = gt.size() < est.size();
  const Trajectory& walked = walk_gt ? gt : est;
  const Trajectory& other = walk_gt ? est : gt;

  std::vector<Candidate> kept;
  for (size_t i = 0; i < walked.size(); ++i) {
    const size_t j = nearestIndex(other, walked[i].time);
    const double dt = std::abs(other[j].time - walked[i].time);
    if (dt > max_dt) continue;
    // Partners are non-decreasing, so a duplicate can only be the previous kept pair.
    if (!kept.empty() && kept.back().partner == j) {
      if (dt < kept.back().dt) kept.back() = {i, j, dt};
      continue;
    }
    kept.push_back({i, j, dt});
  }

  std::vector<PosePair> pairs;
  pairs.reserve(kept.size());
  for (const Candidate& c : kept) {
    pairs.push_back(walk_gt ? PosePair{c.walked, c.partner} : PosePair{c.partner, c.walked});
  }
  return pairs;
}

}  // namespace stlio::eval
