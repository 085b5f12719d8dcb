// stlio-eval: trajectory accuracy (ATE as `evo_ape --align` prints it, drift, RPE), point-label
// accuracy (SA / DA / HA) and static-map accuracy of one stlio run against ground truth.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "stlio/eval/evaluation.hpp"
#include "stlio/eval/plot.hpp"
#include "stlio/eval/report.hpp"

namespace {

constexpr int kFailure = 1;
constexpr int kUsage = 2;

struct Outputs {
  std::string plot_png;
  std::string json_file;
};

void addOptions(CLI::App& app, stlio::eval::EvaluationRequest& r, Outputs& out) {
  app.add_option("SIM_DIR", r.sim_dir,
                 "simulator folder: gt.tum, gt_labels.bag, gt_cloud.pcd (short form, with "
                 "RUN_DIR; each part is evaluated when its two files are there)");
  app.add_option("RUN_DIR", r.run_dir,
                 "run folder (stlio-run --out, stlio-record): trajectory.tum, outputs.bag, "
                 "static_map.pcd");
  app.add_option("--gt", r.gt_tum, "ground-truth trajectory, TUM (t x y z qx qy qz qw)");
  app.add_option("--est", r.est_tum, "estimated trajectory, TUM (trajectory.tum)");
  app.add_option("--labels", r.labels_bag,
                 "stlio outputs.bag: /stlio/labels, one PointCloud2 per input scan, field label "
                 "(0 STATIC 1 DYNAMIC 2 UNRELIABLE 3 FILTERED)");
  app.add_option("--gt-labels", r.gt_labels_bag,
                 "ground-truth gt_labels.bag: /gt/labels, field label (0 static 1 dynamic "
                 "3 no return), optional object_id");
  app.add_option("--map", r.map_pcd, "output static map, PCD (static_map.pcd)");
  app.add_option("--gt-map", r.gt_map_pcd,
                 "ground-truth cloud, PCD with intensity 0 static / 1 dynamic (gt_cloud.pcd)");
  app.add_option("--max-dt", r.trajectory.max_dt,
                 "pose association tolerance in s: each pose of the shorter trajectory takes the "
                 "other's nearest pose in time, kept when |dt| <= this, one-to-one")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--rpe-distance", r.trajectory.rpe_distance,
                 "segment length in m (ground-truth path) of the relative pose error")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--map-radius", r.map_radius,
                 "a ground-truth map point is kept when the output map has a point this close "
                 "(m, inclusive)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag(
      "--map-no-align", [&r](int64_t) { r.map_align = false; },
      "score the map as it is (by default it is moved into the ground truth's frame by "
      "the trajectory's Umeyama alignment, or on a straight path by the first-pose "
      "alignment: the runner's odometry frame starts at the first body pose)");
  app.add_option("--plot", out.plot_png,
                 "write a PNG (gnuplot, pngcairo): top view of ground truth and aligned "
                 "estimate, position error over time; skipped with a warning without gnuplot");
  app.add_option("--json", out.json_file,
                 "also write the JSON line (printed last on stdout) to this file");
}

void writePlotIfAsked(const Outputs& out, stlio::eval::EvaluationReport& report) {
  if (out.plot_png.empty()) return;
  if (!report.trajectory) {
    report.warnings.push_back("--plot: no trajectory evaluated, no plot written");
    return;
  }
  std::string message;
  if (stlio::eval::writePlot(*report.trajectory, out.plot_png, &message) !=
      stlio::eval::PlotResult::kWritten) {
    report.warnings.push_back(message);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "stlio-eval: accuracy of an stlio run against ground truth.\n"
      "  stlio-eval SIM_DIR RUN_DIR [options]\n"
      "  stlio-eval --gt gt.tum --est trajectory.tum [--labels outputs.bag --gt-labels\n"
      "             gt_labels.bag] [--map static_map.pcd --gt-map gt_cloud.pcd] [options]\n"
      "Trajectory: ATE = RMSE of the positions after an SE(3) Umeyama alignment (no scale) of\n"
      "  the estimate onto the ground truth, as `evo_ape tum gt est --align` prints it; the\n"
      "  ground-truth path length of the matched poses, ATE and end drift (first poses aligned)\n"
      "  in % of it; RPE per --rpe-distance of path, KITTI style, in % and deg/m.\n"
      "Labels: scans matched by header stamp (exact, ns), points by index; points FILTERED on\n"
      "  either side excluded. SA = GT-static points not DYNAMIC, DA = GT-dynamic points\n"
      "  DYNAMIC, HA = 2 SA DA / (SA + DA); UNRELIABLE counts as not dynamic.\n"
      "  Registration level (what the ICP sees; same points): supported recall = GT-dynamic\n"
      "  DYNAMIC / GT-dynamic STATIC or DYNAMIC (points with temporal support); false exclusion\n"
      "  = GT-static DYNAMIC / GT-static; UNRELIABLE share of GT-static and of GT-dynamic.\n"
      "  n/a (JSON null) when a denominator is empty.\n"
      "Map: benchmark protocol: a GT point is kept when the map has a point within\n"
      "  --map-radius; SA = static kept, DA = dynamic removed.\n"
      "In the short form a part is evaluated when both its files exist, else told absent;\n"
      "explicit files override the folders' ones. Prints a table, then one line of JSON with\n"
      "all figures. Exit status: 0 ok, 1 failure (missing or bad input), 2 usage error."};
  stlio::eval::EvaluationRequest request;
  Outputs out;
  addOptions(app, request, out);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kUsage;
  }

  stlio::eval::EvaluationReport report;
  try {
    report = stlio::eval::runEvaluation(request);
  } catch (const stlio::eval::UsageError& e) {
    std::cerr << "stlio-eval: " << e.what() << "\nRun with --help for more information.\n";
    return kUsage;
  } catch (const std::exception& e) {
    std::cerr << "stlio-eval: " << e.what() << '\n';
    return kFailure;
  }
  writePlotIfAsked(out, report);

  for (const stlio::eval::Section* s :
       {&report.trajectory_section, &report.labels_section, &report.map_section}) {
    if (s->status == stlio::eval::SectionStatus::kError) {
      std::cerr << "stlio-eval: error: " << s->message << '\n';
    }
  }
  for (const std::string& w : report.warnings) std::cerr << "stlio-eval: warning: " << w << '\n';

  stlio::eval::printTable(std::cout, report);
  const std::string json = stlio::eval::toJsonLine(report);
  std::cout << json << std::endl;
  if (!out.json_file.empty()) {
    std::ofstream file(out.json_file);
    file << json << '\n';
    if (!file) {
      std::cerr << "stlio-eval: cannot write " << out.json_file << '\n';
      return kFailure;
    }
  }
  if (!stlio::eval::succeeded(report)) {
    std::cerr << "stlio-eval: failed (see the errors above, or nothing was there to evaluate)\n";
    return kFailure;
  }
  return 0;
}
