#pragma once
// stlio-run's work: one recording through the estimator into the output folder (DESIGN.md,
// "Offline runner output folder"). The bag is read once in time order; IMU samples and decoded
// scans are fed to stlio::Lio as they come and its results drained after every message, exactly
// as the daemon would see them live.
#include <ostream>
#include <stdexcept>
#include <string>

#include "stlio/run/run_summary.hpp"

namespace stlio::run {

// A failure before any output could be written (bad config, missing bag, topic problems, output
// folder not writable, no IMU messages...). what() is the message for the user.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::string bag;
  std::string config_path;
  std::string out_dir;
  std::string imu_topic;        // overrides input.imu_topic when not empty
  std::string points_topic;     // overrides input.points_topic when not empty
  std::string dynamic_mode;     // overrides dynamic.mode when not empty: off, sequential, joint
  std::string poses_path;       // TUM file of body poses: used instead of the estimator
  double frame_period = 0.1;    // s between benchmark frames (a folder input)
  bool progress = false;        // draw a progress bar on stderr
  bool quiet = false;           // warnings only, no notes
  std::ostream* log = nullptr;  // warnings and notes, one per line; nullptr: silent
};

// Writes DIR/{trajectory.tum, outputs.bag, timing.csv, summary.json}. Throws RunError (or the
// config / topic / output errors, all std::runtime_error) when nothing could be written. A run
// that read the bag but failed as a whole (no point clouds, the estimator never initialised)
// still writes the folder and returns with `error` set: the caller exits non-zero.
RunSummary runBag(const RunOptions& options);

}  // namespace stlio::run
