#pragma once
// What to evaluate and the run of it: explicit files, or the short form SIM_DIR RUN_DIR
// (SIM_DIR: gt.tum, gt_labels.bag, gt_cloud.pcd; RUN_DIR: trajectory.tum, outputs.bag,
// static_map.pcd), each section evaluated when its two files are there.
#include <stdexcept>
#include <string>

#include "stlio/eval/label_files.hpp"
#include "stlio/eval/report.hpp"
#include "stlio/eval/trajectory_metrics.hpp"

namespace stlio::eval {

// A request that cannot mean anything (exit code 2 in stlio-eval).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EvaluationRequest {
  // Explicit files; empty = not given.
  std::string gt_tum, est_tum;
  std::string labels_bag, gt_labels_bag;
  std::string map_pcd, gt_map_pcd;
  // Short form; both or neither.
  std::string sim_dir, run_dir;

  TrajectoryOptions trajectory;
  LabelFileOptions labels;
  double map_radius = 0.05;
  // The runner's map is in its odometry frame (origin at the first body pose); the ground truth
  // in the simulator's world. true: when the trajectory section succeeded, the map is moved by
  // the trajectory's alignment (est -> gt): Umeyama as for the ATE, or on a straight path, where
  // that leaves the roll about the line open, the first-pose alignment.
  bool map_align = true;
};

// Rules: a section any of whose files was given explicitly is requested: its files must exist
// (else the section is an error). A section taken only from the folders is skipped, with the
// reason, when a file is absent. Throws UsageError for one file of a pair given without the
// folders, only one folder, or nothing to evaluate at all; std::runtime_error for a folder that
// does not exist. Errors inside a section are reported in it, not thrown.
EvaluationReport runEvaluation(const EvaluationRequest& request);

// True when no section failed and at least one was evaluated.
bool succeeded(const EvaluationReport& report);

}  // namespace stlio::eval
