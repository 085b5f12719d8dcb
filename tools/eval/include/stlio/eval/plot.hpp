#pragma once
// A PNG of a trajectory evaluation drawn by gnuplot (pngcairo): left the top view (x-y) of the
// ground truth and the aligned estimate, right the position error over time.
#include <string>

#include "stlio/eval/trajectory_metrics.hpp"

namespace stlio::eval {

enum class PlotResult { kWritten, kGnuplotMissing, kFailed };

// The data and the script go to a fresh temporary folder; gnuplot runs there (fork/exec, no
// shell, the script names only that folder's own files) and the PNG is then copied to png_path.
// On anything but kWritten, *message says why.
PlotResult writePlot(const TrajectoryMetrics& metrics, const std::string& png_path,
                     std::string* message);

}  // namespace stlio::eval
