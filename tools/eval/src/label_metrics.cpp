#include "stlio/eval/label_metrics.hpp"

#include "stlio/eval/statistics.hpp"

namespace stlio::eval {
namespace {

// Row of the confusion matrix for a GT label, or -1 for a value outside the contract.
int gtClass(uint8_t label) {
  switch (label) {
    case static_cast<uint8_t>(GtLabel::kStatic):
      return 0;
    case static_cast<uint8_t>(GtLabel::kDynamic):
      return 1;
    case static_cast<uint8_t>(GtLabel::kFiltered):
      return 2;
    default:
      return -1;
  }
}

}  // namespace

void LabelAccumulator::addScan(const std::string& scan, const std::vector<uint8_t>& gt,
                               const std::vector<uint8_t>& output,
                               const std::vector<uint16_t>& object_ids) {
  if (gt.size() != output.size()) {
    throw LabelError("scan " + scan + ": the output has " + std::to_string(output.size()) +
                     " points, the ground truth " + std::to_string(gt.size()));
  }
  if (!object_ids.empty() && object_ids.size() != gt.size()) {
    throw LabelError("scan " + scan + ": " + std::to_string(object_ids.size()) +
                     " object ids for " + std::to_string(gt.size()) + " points");
  }
  // Validate first so that a bad scan leaves the counts untouched.
  for (size_t i = 0; i < gt.size(); ++i) {
    if (gtClass(gt[i]) < 0) {
      throw LabelError("scan " + scan + ", point " + std::to_string(i) + ": ground-truth label " +
                       std::to_string(gt[i]) + " (expected 0 static, 1 dynamic, 3 filtered)");
    }
    if (output[i] >= kOutputLabelCount) {
      throw LabelError("scan " + scan + ", point " + std::to_string(i) + ": output label " +
                       std::to_string(output[i]) +
                       " (expected 0 STATIC, 1 DYNAMIC, 2 UNRELIABLE, 3 FILTERED)");
    }
  }

  LabelMetrics& c = counts_;
  ++c.scans;
  c.points += gt.size();
  const auto dynamic = static_cast<uint8_t>(OutputLabel::kDynamic);
  const auto filtered = static_cast<uint8_t>(OutputLabel::kFiltered);
  const auto unreliable = static_cast<uint8_t>(OutputLabel::kUnreliable);
  for (size_t i = 0; i < gt.size(); ++i) {
    const int row = gtClass(gt[i]);
    const uint8_t out = output[i];
    ++c.confusion[static_cast<size_t>(row)][out];
    const bool gt_filtered = row == 2;
    const bool est_filtered = out == filtered;
    c.gt_filtered += gt_filtered ? 1 : 0;
    c.est_filtered += est_filtered ? 1 : 0;
    if (gt_filtered || est_filtered) {
      ++c.excluded;
      continue;
    }
    ++c.evaluated;
    c.unreliable += out == unreliable ? 1 : 0;
    if (row == 0) {
      ++c.gt_static;
      c.static_kept += out != dynamic ? 1 : 0;
    } else {
      ++c.gt_dynamic;
      c.dynamic_caught += out == dynamic ? 1 : 0;
      if (!object_ids.empty() && object_ids[i] > 0) {
        ObjectCounts& o = c.objects[object_ids[i]];
        ++o.points;
        o.caught += out == dynamic ? 1 : 0;
      }
    }
  }
}

LabelMetrics LabelAccumulator::result() const {
  LabelMetrics m = counts_;
  m.sa = fraction(m.static_kept, m.gt_static);
  m.da = fraction(m.dynamic_caught, m.gt_dynamic);
  m.ha = harmonicAccuracy(m.sa, m.da);
  m.excluded_share = fraction(m.excluded, m.points);
  m.unreliable_share = fraction(m.unreliable, m.evaluated);

  // Rows static / dynamic, columns STATIC..UNRELIABLE: exactly the evaluated points.
  const auto& gt_static = m.confusion[0];
  const auto& gt_dynamic = m.confusion[1];
  const size_t dyn = static_cast<size_t>(OutputLabel::kDynamic);
  const size_t unrel = static_cast<size_t>(OutputLabel::kUnreliable);
  const size_t stat = static_cast<size_t>(OutputLabel::kStatic);
  m.supported_recall = fraction(gt_dynamic[dyn], gt_dynamic[stat] + gt_dynamic[dyn]);
  m.false_exclusion = fraction(gt_static[dyn], m.gt_static);
  m.unreliable_share_static = fraction(gt_static[unrel], m.gt_static);
  m.unreliable_share_dynamic = fraction(gt_dynamic[unrel], m.gt_dynamic);
  return m;
}

}  // namespace stlio::eval
