#include "stlio/core/dynamic_detector.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <limits>

namespace stlio {

const char* toString(DynamicMode mode) {
  switch (mode) {
    case DynamicMode::kOff:
      return "off";
    case DynamicMode::kSequential:
      return "sequential";
    case DynamicMode::kJoint:
      return "joint";
  }
  return "?";
}

const char* toString(Neighbourhood n) { return n == Neighbourhood::kCells ? "cells" : "nearest"; }

DynamicDetector::DynamicDetector(const DynamicConfig& config)
    : config_(config),
      window_(config.window),
      classifier_(config.stability),
      last_frame_time_(-std::numeric_limits<double>::infinity()) {
  for (double cell : config.grid_cells)
    grids_.emplace_back(TemporalMomentGridConfig{config.window.window_seconds, cell});
  for (const TemporalMomentGrid& g : grids_) grid_levels_.push_back(&g);
}

void DynamicDetector::begin(double end_time, std::vector<Eigen::Vector3d> body,
                            std::vector<double> times) {
  end_time_ = end_time;
  times_ = std::move(times);
  // The window's expiry and the classifier's per-scan index touch disjoint state.
  tbb::parallel_invoke(
      [&] {
        window_.expire(end_time);
        tbb::parallel_for(size_t{0}, grids_.size(), [&](size_t g) { grids_[g].expire(end_time); });
      },
      [&] { classifier_.reset(std::move(body), times_); });
}

void DynamicDetector::classify(const Eigen::Isometry3d& world_T_body) {
  if (config_.neighbourhood == Neighbourhood::kCells)
    classifier_.classify(grid_levels_, world_T_body);
  else
    classifier_.classify(window_, world_T_body);
}

void DynamicDetector::commit(const std::vector<Eigen::Vector3d>& world_points) {
  // A scan ending before the last one (clock jitter, reordered input) must not break the
  // window's time order: its frame is filed at the newest time, its points keep their own.
  const double frame_time = std::max(end_time_, last_frame_time_);
  last_frame_time_ = frame_time;
  if (config_.neighbourhood == Neighbourhood::kCells) {
    tbb::parallel_for(size_t{0}, grids_.size(),
                      [&](size_t g) { grids_[g].insertFrame(frame_time, world_points, times_); });
  } else {
    window_.insertFrame(frame_time, world_points, times_);
  }
}

size_t DynamicDetector::memoryBytes() const {
  size_t bytes = window_.memoryBytes();
  for (const TemporalMomentGrid& g : grids_) bytes += g.memoryBytes();
  return bytes;
}

}  // namespace stlio
