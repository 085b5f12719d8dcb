#include "stlio/eval/evaluation.hpp"

#include <filesystem>
#include <functional>

#include "stlio/eval/map_files.hpp"
#include "stlio/eval/trajectory_files.hpp"

namespace stlio::eval {
namespace {

namespace fs = std::filesystem;

// One input file of a section: explicit, from a folder, or not there.
struct Input {
  std::string role;    // as in the JSON: gt, est...
  std::string option;  // the command-line option that sets it
  std::string path;
  bool explicit_path = false;
};

Input resolve(const std::string& role, const std::string& option, const std::string& given,
              const std::string& dir, const char* file_name) {
  Input in{role, option, given, !given.empty()};
  if (given.empty() && !dir.empty()) in.path = (fs::path(dir) / file_name).string();
  return in;
}

// Fills section.status/message/inputs and runs `evaluate` when both inputs are usable.
void runSection(Section& section, const Input& a, const Input& b,
                const std::function<void(const std::string&, const std::string&)>& evaluate) {
  const bool requested = a.explicit_path || b.explicit_path;
  if (a.path.empty() && b.path.empty()) {
    section.message = "not requested";
    return;
  }
  section.inputs = {{a.role, a.path}, {b.role, b.path}};
  for (const Input* in : {&a, &b}) {
    std::error_code ec;
    if (fs::is_regular_file(in->path, ec)) continue;
    if (requested) {
      section.status = SectionStatus::kError;
      section.message = "no such file: " + in->path + " (" + in->option + ")";
    } else {
      section.message = in->path + " absent";
    }
    return;
  }
  try {
    evaluate(a.path, b.path);
    section.status = SectionStatus::kOk;
  } catch (const std::exception& e) {
    section.status = SectionStatus::kError;
    section.message = e.what();
  }
}

// Without the folders, the two files of a pair come together.
void requirePair(const std::string& a, const char* a_option, const std::string& b,
                 const char* b_option) {
  if (a.empty() == b.empty()) return;
  throw UsageError(std::string(a.empty() ? b_option : a_option) + " needs " +
                   (a.empty() ? a_option : b_option) + " (or SIM_DIR RUN_DIR)");
}

void requireDir(const std::string& dir, const char* what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error(std::string(what) + " " + dir + " is not a directory");
}

}  // namespace

EvaluationReport runEvaluation(const EvaluationRequest& r) {
  if (r.sim_dir.empty() != r.run_dir.empty()) {
    throw UsageError("the short form needs both SIM_DIR and RUN_DIR");
  }
  const bool have_dirs = !r.sim_dir.empty();
  const bool any_file =
      !(r.gt_tum + r.est_tum + r.labels_bag + r.gt_labels_bag + r.map_pcd + r.gt_map_pcd).empty();
  if (!have_dirs && !any_file) {
    throw UsageError(
        "nothing to evaluate: give SIM_DIR RUN_DIR, or --gt/--est, "
        "--labels/--gt-labels, --map/--gt-map");
  }
  if (!have_dirs) {
    requirePair(r.gt_tum, "--gt", r.est_tum, "--est");
    requirePair(r.gt_labels_bag, "--gt-labels", r.labels_bag, "--labels");
    requirePair(r.gt_map_pcd, "--gt-map", r.map_pcd, "--map");
  } else {
    requireDir(r.sim_dir, "SIM_DIR");
    requireDir(r.run_dir, "RUN_DIR");
  }

  EvaluationReport report;
  runSection(report.trajectory_section, resolve("gt", "--gt", r.gt_tum, r.sim_dir, "gt.tum"),
             resolve("est", "--est", r.est_tum, r.run_dir, "trajectory.tum"),
             [&](const std::string& gt, const std::string& est) {
               report.trajectory = evaluateTrajectoryFiles(gt, est, r.trajectory);
               if (report.trajectory->alignment_degenerate) {
                 report.warnings.push_back(
                     "matched positions are (nearly) collinear: the rotation about their line "
                     "is undetermined (evo refuses such input); the ATE is still the minimum");
               }
             });
  runSection(report.labels_section,
             resolve("gt_labels", "--gt-labels", r.gt_labels_bag, r.sim_dir, "gt_labels.bag"),
             resolve("labels", "--labels", r.labels_bag, r.run_dir, "outputs.bag"),
             [&](const std::string& gt, const std::string& out) {
               report.labels = evaluateLabelFiles(out, gt, r.labels);
               const LabelFileMetrics& l = *report.labels;
               if (l.gt_only_scans + l.output_only_scans > 0) {
                 report.warnings.push_back(
                     std::to_string(l.gt_only_scans) + " ground-truth scan(s) without output, " +
                     std::to_string(l.output_only_scans) + " output scan(s) without ground truth");
               }
               if (l.xyz_mismatch_points > 0) {
                 report.warnings.push_back(std::to_string(l.xyz_mismatch_points) +
                                           " label point(s) whose x y z differ from the ground "
                                           "truth's: are the points in input order?");
               }
             });
  runSection(report.map_section,
             resolve("gt_map", "--gt-map", r.gt_map_pcd, r.sim_dir, "gt_cloud.pcd"),
             resolve("map", "--map", r.map_pcd, r.run_dir, "static_map.pcd"),
             [&](const std::string& gt, const std::string& map) {
               const Eigen::Isometry3d* to_gt = nullptr;
               std::string how = "none";
               if (r.map_align && report.trajectory) {
                 const TrajectoryMetrics& t = *report.trajectory;
                 to_gt = t.alignment_degenerate ? &t.first_pose_alignment : &t.alignment;
                 how = t.alignment_degenerate ? "first_pose" : "umeyama";
               }
               report.map = evaluateMapFiles(map, gt, r.map_radius, to_gt);
               report.map->alignment = how;
             });
  return report;
}

bool succeeded(const EvaluationReport& report) {
  bool any_ok = false;
  for (const Section* s :
       {&report.trajectory_section, &report.labels_section, &report.map_section}) {
    if (s->status == SectionStatus::kError) return false;
    any_ok = any_ok || s->status == SectionStatus::kOk;
  }
  return any_ok;
}

}  // namespace stlio::eval
