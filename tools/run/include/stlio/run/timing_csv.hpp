#pragma once
// DIR/timing.csv: one line per input scan with the wall-clock ms of every estimator stage and
// the scan's counters. This file (like summary.json) carries run timings, so it differs between
// runs; trajectory.tum and outputs.bag do not.
#include <cstdint>
#include <fstream>
#include <string>

#include "stlio/core/lio.hpp"

namespace stlio::run {

// The columns, in order (also the header line).
inline constexpr const char* kTimingColumns =
    "stamp,propagate_ms,undistort_ms,downsample_ms,stability_ms,registration_ms,map_update_ms,"
    "mapping_ms,labels_ms,scc_map_ms,static_map_ms,total_ms,points,downsampled,matched,"
    "iterations,degeneracy_rotation,"
    "degeneracy_position,condition_rotation,condition_position,stable,unstable,unreliable,"
    "searches,fits,clusters,dynamic_clusters,false_positive_clusters,small_clusters,"
    "outlier_clusters,isolated_points,grown_points,long_term_points,map_points,state";

class TimingCsv {
 public:
  explicit TimingCsv(const std::string& path);  // throws std::runtime_error naming the path
  // input_points: points of the input message (finite or not).
  void add(const ScanResult& result, uint32_t input_points);
  // A scan the estimator did not process: zero times and counters, `state` e.g. decode_error.
  void addUnprocessed(int64_t header_stamp_ns, uint32_t input_points, const char* state);
  void close();  // throws std::runtime_error when the data did not reach the file

 private:
  std::string path_;
  std::ofstream out_;
};

// "1700000000.100000000": exact decimal seconds of a ns stamp.
std::string formatStamp(int64_t stamp_ns);

}  // namespace stlio::run
