#pragma once
// Pairing of estimated and ground-truth poses by timestamp, the way evo's associate_trajectories
// does it (evo/core/sync.py, called by evo_ape with the reference first):
//  - the trajectory with fewer poses is walked (the estimate when both have as many); for each of
//    its poses the other trajectory's pose of nearest time is taken (on a tie, the earlier one);
//  - the pair is kept when |dt| <= max_dt;
//  - one-to-one: should two poses pick the same partner (possible only across a gap in the longer
//    trajectory), only the pair with the smaller |dt| is kept; evo pairs that pose twice. On
//    regular data (the usual case: scans at 10 Hz, ground truth as dense or denser) both agree.
// Both trajectories must be in non-decreasing time order.
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "stlio/eval/pose.hpp"

namespace stlio::eval {

struct PosePair {
  size_t gt = 0;   // index into the ground truth
  size_t est = 0;  // index into the estimate
};

// Pairs in increasing time order. Throws std::invalid_argument for a negative max_dt or a
// trajectory whose times decrease (naming the index).
std::vector<PosePair> associateByTime(const Trajectory& gt, const Trajectory& est, double max_dt);

}  // namespace stlio::eval
