#include <nlohmann/json.hpp>

#include "stlio/eval/report.hpp"

namespace stlio::eval {
namespace {

// Keys in insertion order: status first, figures in reading order.
using json = nlohmann::ordered_json;

const char* statusText(SectionStatus s) {
  switch (s) {
    case SectionStatus::kOk:
      return "ok";
    case SectionStatus::kError:
      return "error";
    case SectionStatus::kSkipped:
      break;
  }
  return "skipped";
}

json statsJson(const ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std_dev}, {"min", s.min},   {"max", s.max},   {"sse", s.sse}};
}

json trajectoryJson(const TrajectoryMetrics& m) {
  json j;
  j["gt_poses"] = m.gt_poses;
  j["est_poses"] = m.est_poses;
  j["matched"] = m.matched;
  j["unmatched_gt"] = m.unmatched_gt;
  j["unmatched_est"] = m.unmatched_est;
  j["max_dt_s"] = m.max_dt;
  j["time_start_s"] = m.time_start;
  j["time_end_s"] = m.time_end;
  j["ate_m"] = statsJson(m.ate);
  j["path_length_m"] = m.path_length;
  j["ate_percent_of_path"] = m.ate_percent;
  j["end_drift_m"] = m.end_drift;
  j["end_drift_percent_of_path"] = m.end_drift_percent;
  j["alignment_degenerate"] = m.alignment_degenerate;
  const Eigen::Matrix4d t = m.alignment.matrix();
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({t(r, 0), t(r, 1), t(r, 2), t(r, 3)});
  j["alignment"] = rows;
  j["rpe"] = {{"distance_m", m.rpe.distance},
              {"segments", m.rpe.segments},
              {"translation_percent", statsJson(m.rpe.translation_percent)},
              {"rotation_deg_per_m", statsJson(m.rpe.rotation_deg_per_m)}};
  return j;
}

json labelsJson(const LabelFileMetrics& f) {
  const LabelMetrics& m = f.labels;
  json j;
  j["scans"] = {{"matched", m.scans},
                {"gt", f.gt_scans},
                {"output", f.output_scans},
                {"gt_only", f.gt_only_scans},
                {"output_only", f.output_only_scans}};
  j["points"] = m.points;
  j["evaluated"] = m.evaluated;
  j["excluded_filtered"] = m.excluded;
  j["excluded_share"] = m.excluded_share;
  j["gt_filtered"] = m.gt_filtered;
  j["output_filtered"] = m.est_filtered;
  j["gt_static"] = m.gt_static;
  j["gt_dynamic"] = m.gt_dynamic;
  j["static_kept"] = m.static_kept;
  j["dynamic_caught"] = m.dynamic_caught;
  j["unreliable"] = m.unreliable;
  j["unreliable_share"] = m.unreliable_share;
  j["sa"] = m.sa;
  j["da"] = m.da;
  j["ha"] = m.ha;
  j["xyz_mismatch_points"] = f.xyz_mismatch_points;
  j["supported_recall"] = m.supported_recall;
  j["false_exclusion"] = m.false_exclusion;
  j["unreliable_share_static"] = m.unreliable_share_static;
  j["unreliable_share_dynamic"] = m.unreliable_share_dynamic;
  const char* rows[kGtClassCount] = {"gt_static", "gt_dynamic", "gt_filtered"};
  json confusion;
  for (int r = 0; r < kGtClassCount; ++r) {
    const auto& c = m.confusion[static_cast<size_t>(r)];
    confusion[rows[r]] = {
        {"STATIC", c[0]}, {"DYNAMIC", c[1]}, {"UNRELIABLE", c[2]}, {"FILTERED", c[3]}};
  }
  j["confusion"] = confusion;
  if (f.object_ids) {
    json objects = json::array();
    for (const auto& [id, o] : m.objects) {
      objects.push_back({{"id", id},
                         {"points", o.points},
                         {"caught", o.caught},
                         {"da", o.points ? static_cast<double>(o.caught) / o.points : 0.0}});
    }
    j["objects"] = objects;
  }
  return j;
}

json mapJson(const MapMetrics& m) {
  return {{"radius_m", m.radius},
          {"alignment", m.alignment},
          {"output_points", m.output_points},
          {"gt_points", m.gt_points},
          {"gt_non_finite", m.gt_non_finite},
          {"gt_static", m.gt_static},
          {"gt_dynamic", m.gt_dynamic},
          {"static_kept", m.static_kept},
          {"dynamic_removed", m.dynamic_removed},
          {"sa", m.sa},
          {"da", m.da},
          {"ha", m.ha}};
}

json sectionJson(const Section& s) {
  json j;
  j["status"] = statusText(s.status);
  if (!s.message.empty()) j["message"] = s.message;
  for (const auto& [role, path] : s.inputs) j["inputs"][role] = path;
  return j;
}

}  // namespace

std::string toJsonLine(const EvaluationReport& report) {
  json j;
  j["trajectory"] = sectionJson(report.trajectory_section);
  if (report.trajectory) j["trajectory"].update(trajectoryJson(*report.trajectory));
  j["labels"] = sectionJson(report.labels_section);
  if (report.labels) j["labels"].update(labelsJson(*report.labels));
  j["map"] = sectionJson(report.map_section);
  if (report.map) j["map"].update(mapJson(*report.map));
  j["warnings"] = report.warnings;
  // NaN and infinities are written as null; replace invalid UTF-8 in paths instead of throwing.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace stlio::eval
