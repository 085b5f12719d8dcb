#pragma once
// Point-wise dynamic-object metrics over per-scan labels (DESIGN.md, Evaluation):
//   SA = GT-static points not labelled DYNAMIC / GT-static points
//   DA = GT-dynamic points labelled DYNAMIC / GT-dynamic points
//   HA = 2 SA DA / (SA + DA)
// over the points that neither side marks FILTERED; those are excluded and their share reported.
// UNRELIABLE counts as "not dynamic": kept for SA, missed for DA.
// Registration-level figures (what the IEKF's point exclusion sees), over the same points:
//   supported_recall  = GT-dynamic labelled DYNAMIC / GT-dynamic labelled STATIC or DYNAMIC
//   false_exclusion   = GT-static labelled DYNAMIC / GT-static
//   unreliable_share_static / _dynamic = GT-static / GT-dynamic points labelled UNRELIABLE
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "stlio/eval/labels.hpp"

namespace stlio::eval {

class LabelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ObjectCounts {
  size_t points = 0;  // evaluated GT-dynamic points of this object
  size_t caught = 0;  // of which labelled DYNAMIC
};

struct LabelMetrics {
  size_t scans = 0;
  size_t points = 0;     // all points of the evaluated scans
  size_t evaluated = 0;  // points FILTERED by neither side
  size_t excluded = 0;
  size_t gt_filtered = 0;   // GT says no return
  size_t est_filtered = 0;  // output says FILTERED
  size_t gt_static = 0;     // evaluated
  size_t gt_dynamic = 0;
  size_t static_kept = 0;
  size_t dynamic_caught = 0;
  size_t unreliable = 0;  // evaluated points labelled UNRELIABLE
  // confusion[gt class: static, dynamic, filtered][output label 0..3], all points.
  std::array<std::array<size_t, kOutputLabelCount>, kGtClassCount> confusion{};
  std::map<uint16_t, ObjectCounts> objects;  // by object_id (> 0), when the GT carries ids

  double sa = 0.0;  // NaN when undefined (no points of that class)
  double da = 0.0;
  double ha = 0.0;
  double excluded_share = 0.0;
  double unreliable_share = 0.0;  // of the evaluated points

  // Registration level, from the confusion matrix; NaN when the denominator is empty.
  double supported_recall = 0.0;  // dynamic caught among dynamic points with temporal support
  double false_exclusion = 0.0;   // static points the registration would drop as DYNAMIC
  double unreliable_share_static = 0.0;
  double unreliable_share_dynamic = 0.0;
};

class LabelAccumulator {
 public:
  // One scan: gt and output labels point by point; object_ids empty or of the same size.
  // Throws LabelError naming `scan` for different sizes or label values outside the contract.
  void addScan(const std::string& scan, const std::vector<uint8_t>& gt,
               const std::vector<uint8_t>& output, const std::vector<uint16_t>& object_ids);
  LabelMetrics result() const;

 private:
  LabelMetrics counts_;
};

}  // namespace stlio::eval
