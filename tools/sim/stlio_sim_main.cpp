// stlio-sim: simulates a scenario (dynamic scene, LiDAR, IMU) with exact ground truth.
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "stlio/sim/scenario.hpp"
#include "stlio/sim/simulator.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "stlio-sim: simulate a dynamic scene seen by a LiDAR + IMU, with exact ground truth.\n"
      "Writes OUTDIR/data.bag (IMU + clouds as real drivers publish them), gt.tum, "
      "gt_labels.bag,\ngt_imu_bias.csv, pcd/ frames + gt_cloud.pcd (benchmark format), "
      "sim_summary.json.\nWith only OUTDIR, the built-in street-walk scenario is used."};
  std::vector<std::string> positional;
  std::string sensor;
  double duration = 0;
  long long seed = -1;
  int threads = 2;
  bool no_benchmark = false, quiet = false;
  app.add_option("SCENARIO_AND_OUTDIR", positional, "[SCENARIO.yaml] OUTDIR")
      ->required()
      ->expected(1, 2);
  app.add_option("--sensor", sensor,
                 "replace the scenario's sensor: vlp16, hdl32e, os1-64, os1-128, mid360, avia");
  app.add_option("--duration", duration, "override the sequence length, s")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "override the scenario's random seed")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "ray-casting threads (output is identical for any count)")
      ->check(CLI::Range(1, 64));
  app.add_flag("--no-benchmark", no_benchmark, "skip the pcd/ frames and gt_cloud.pcd");
  app.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);

  try {
    std::string text, origin = "builtin:street_walk";
    if (positional.size() == 2) {
      origin = positional[0];
      std::ifstream in(origin);
      if (!in) throw std::runtime_error("cannot open scenario file '" + origin + "'");
      std::stringstream s;
      s << in.rdbuf();
      text = s.str();
    } else {
      text = stlio::sim::builtinScenarioYaml();
    }
    stlio::sim::Scenario scenario = stlio::sim::parseScenario(text, origin, sensor);
    if (duration > 0) scenario.duration = duration;
    if (seed >= 0) scenario.seed = static_cast<uint64_t>(seed);

    stlio::sim::SimOptions options;
    options.out_dir = positional.back();
    options.scenario_text = text;
    options.benchmark_frames = !no_benchmark;
    options.threads = threads;
    // Redrawn once per percent, and only on a terminal: logs stay clean.
    const bool show = !quiet && isatty(fileno(stderr));
    int last_percent = -1;
    auto bar = [&](double f) {
      const int percent = static_cast<int>(f * 100);
      if (!show || percent == last_percent) return;
      last_percent = percent;
      const int width = 40, filled = static_cast<int>(f * width);
      std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%", filled,
                   "########################################", width - filled, "", 100 * f);
      if (f >= 1) std::fprintf(stderr, "\n");
    };
    const stlio::sim::SimSummary summary = stlio::sim::runSimulation(scenario, options, bar);
    std::printf(
        "scenario %s, sensor %s: %llu scans in %.1f s, %.0f points/scan, dynamic share "
        "%.1f %%, path %.1f m -> %s\n",
        scenario.name.c_str(), scenario.sensor.name.c_str(),
        static_cast<unsigned long long>(summary.scans), summary.seconds, summary.pointsPerScan(),
        100 * summary.dynamicShare(), summary.path_length, options.out_dir.c_str());
    std::printf("%s\n", stlio::sim::summaryJson(scenario, summary).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stlio-sim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
