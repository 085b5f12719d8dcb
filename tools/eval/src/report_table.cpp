#include <fmt/format.h>

#include <cmath>

#include "stlio/eval/report.hpp"

namespace stlio::eval {
namespace {

std::string percent(double fraction) {
  return std::isnan(fraction) ? "n/a" : fmt::format("{:.2f} %", fraction * 100.0);
}

std::string number(double v, const char* spec = "{:.4f}") {
  return std::isnan(v) ? "n/a" : fmt::format(fmt::runtime(spec), v);
}

void printHeader(std::ostream& out, const char* title, const Section& s) {
  out << title;
  for (const auto& [role, path] : s.inputs) out << "  " << role << ": " << path;
  out << '\n';
  if (s.status == SectionStatus::kSkipped) out << "  skipped: " << s.message << '\n';
  if (s.status == SectionStatus::kError) out << "  ERROR: " << s.message << '\n';
}

void printStats(std::ostream& out, const char* label, const ErrorStats& s) {
  out << fmt::format("  {:<17}rmse {}  mean {}  median {}  std {}  min {}  max {}\n", label,
                     number(s.rmse), number(s.mean), number(s.median), number(s.std_dev),
                     number(s.min), number(s.max));
}

void printTrajectory(std::ostream& out, const TrajectoryMetrics& m) {
  out << fmt::format("  {:<17}gt {}, est {}, matched {} (unmatched: gt {}, est {}), max_dt {} s\n",
                     "poses", m.gt_poses, m.est_poses, m.matched, m.unmatched_gt, m.unmatched_est,
                     m.max_dt);
  out << fmt::format("  {:<17}{:.6f} .. {:.6f} s ({:.3f} s)\n", "matched time", m.time_start,
                     m.time_end, m.time_end - m.time_start);
  printStats(out, "ATE [m]", m.ate);
  out << fmt::format("  {:<17}{:.3f} m; ATE RMSE = {} % of it\n", "path length", m.path_length,
                     number(m.ate_percent, "{:.3f}"));
  out << fmt::format("  {:<17}{} m = {} % of path (first poses aligned)\n", "end drift",
                     number(m.end_drift), number(m.end_drift_percent, "{:.3f}"));
  const std::string rpe_label = fmt::format("RPE per {:g} m", m.rpe.distance);
  if (m.rpe.segments == 0) {
    out << fmt::format("  {:<17}n/a (path shorter than {:g} m)\n", rpe_label, m.rpe.distance);
  } else {
    out << fmt::format("  {:<17}trans {} % (max {}), rot {} deg/m (max {}), {} segments\n",
                       rpe_label, number(m.rpe.translation_percent.mean, "{:.3f}"),
                       number(m.rpe.translation_percent.max, "{:.3f}"),
                       number(m.rpe.rotation_deg_per_m.mean), number(m.rpe.rotation_deg_per_m.max),
                       m.rpe.segments);
  }
}

// What the registration sees: DYNAMIC points are left out of the ICP, UNRELIABLE ones have no
// temporal support to decide on.
void printRegistrationLevel(std::ostream& out, const LabelMetrics& m) {
  const auto& st = m.confusion[0];
  const auto& dy = m.confusion[1];
  out << "  registration-level\n";
  out << fmt::format("  {:<23}{:>9}  GT-dynamic DYNAMIC among those STATIC or DYNAMIC ({} / {})\n",
                     "  supported recall", percent(m.supported_recall), dy[1], dy[0] + dy[1]);
  out << fmt::format("  {:<23}{:>9}  GT-static labelled DYNAMIC, dropped from the ICP ({} / {})\n",
                     "  false exclusion", percent(m.false_exclusion), st[1], m.gt_static);
  out << fmt::format("  {:<23}{:>9}  GT-static labelled UNRELIABLE ({} / {})\n",
                     "  unreliable static", percent(m.unreliable_share_static), st[2], m.gt_static);
  out << fmt::format("  {:<23}{:>9}  GT-dynamic labelled UNRELIABLE ({} / {})\n",
                     "  unreliable dynamic", percent(m.unreliable_share_dynamic), dy[2],
                     m.gt_dynamic);
}

void printLabels(std::ostream& out, const LabelFileMetrics& f) {
  const LabelMetrics& m = f.labels;
  out << fmt::format("  {:<17}matched {} (gt {}, output {}; gt only {}, output only {})\n", "scans",
                     m.scans, f.gt_scans, f.output_scans, f.gt_only_scans, f.output_only_scans);
  out << fmt::format("  {:<17}{}, evaluated {}, FILTERED (either side) {} = {}\n", "points",
                     m.points, m.evaluated, m.excluded, percent(m.excluded_share));
  out << fmt::format("  {:<17}SA {} ({} / {})  DA {} ({} / {})  HA {}\n", "accuracy", percent(m.sa),
                     m.static_kept, m.gt_static, percent(m.da), m.dynamic_caught, m.gt_dynamic,
                     percent(m.ha));
  out << fmt::format("  {:<17}{} of evaluated points ({})\n", "UNRELIABLE",
                     percent(m.unreliable_share), m.unreliable);
  out << fmt::format("  {:<17}{:>12}{:>12}{:>12}{:>12}\n", "confusion", "STATIC", "DYNAMIC",
                     "UNRELIABLE", "FILTERED");
  const char* rows[kGtClassCount] = {"  gt static", "  gt dynamic", "  gt no return"};
  for (int r = 0; r < kGtClassCount; ++r) {
    const auto& c = m.confusion[static_cast<size_t>(r)];
    out << fmt::format("  {:<17}{:>12}{:>12}{:>12}{:>12}\n", rows[r], c[0], c[1], c[2], c[3]);
  }
  printRegistrationLevel(out, m);
  for (const auto& [id, o] : m.objects) {
    out << fmt::format("  {:<17}DA {} ({} / {})\n", fmt::format("object {}", id),
                       percent(fraction(o.caught, o.points)), o.caught, o.points);
  }
}

void printMap(std::ostream& out, const MapMetrics& m) {
  out << fmt::format("  {:<17}gt {} (static {}, dynamic {}, non-finite {}), output {}\n", "points",
                     m.gt_points, m.gt_static, m.gt_dynamic, m.gt_non_finite, m.output_points);
  out << fmt::format("  {:<17}SA {} ({} / {})  DA {} ({} / {})  HA {}   radius {} m\n", "accuracy",
                     percent(m.sa), m.static_kept, m.gt_static, percent(m.da), m.dynamic_removed,
                     m.gt_dynamic, percent(m.ha), m.radius);
  if (m.aligned) out << fmt::format("  {:<17}moved by the {} alignment\n", "frame", m.alignment);
}

}  // namespace

void printTable(std::ostream& out, const EvaluationReport& report) {
  printHeader(out, "Trajectory", report.trajectory_section);
  if (report.trajectory) printTrajectory(out, *report.trajectory);
  printHeader(out, "Labels", report.labels_section);
  if (report.labels) printLabels(out, *report.labels);
  printHeader(out, "Static map", report.map_section);
  if (report.map) printMap(out, *report.map);
}

}  // namespace stlio::eval
