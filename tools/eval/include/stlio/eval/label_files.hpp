#pragma once
// Label metrics from files: stlio's outputs.bag (/stlio/labels) against the simulator's
// gt_labels.bag (/gt/labels). Scans are matched by header stamp exactly (ns), points by index.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stlio/eval/label_metrics.hpp"

namespace stlio::eval {

struct LabelFileOptions {
  std::string output_topic = "/stlio/labels";
  std::string gt_topic = "/gt/labels";
  // Points whose x, y or z differ by more than this between the two clouds are counted (a sign
  // that the points are not in the same order); both non-finite counts as equal.
  double xyz_tolerance = 1e-3;
};

struct LabelFileMetrics {
  LabelMetrics labels;
  size_t gt_scans = 0;
  size_t output_scans = 0;
  size_t gt_only_scans = 0;      // ground-truth scans the output lacks
  size_t output_only_scans = 0;  // output scans without ground truth
  size_t xyz_mismatch_points = 0;
  bool object_ids = false;  // the ground truth carried object_id
};

// Throws std::runtime_error (LabelError or io::BagError) naming the file and the scan: unreadable
// bag, missing topic, a cloud io::CloudLayout rejects, missing or non-integer label fields,
// different point counts, duplicate stamps, no scan in common (the message gives both stamp
// ranges).
LabelFileMetrics evaluateLabelFiles(const std::string& output_bag, const std::string& gt_bag,
                                    const LabelFileOptions& options = {});

}  // namespace stlio::eval
