// stlio-run's command line: exit status 2 for usage errors, 1 for failures with a clear message,
// 0 with the output folder written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../eval/run_program.hpp"
#include "run_test_data.hpp"

namespace fs = std::filesystem;
using stlio::eval::test::ProgramResult;
using stlio::eval::test::runProgram;
using namespace stlio::run::test;

namespace {

ProgramResult stlioRun(const std::vector<std::string>& args, const fs::path& work) {
  fs::create_directories(work);
  std::vector<std::string> argv{STLIO_RUN_PROGRAM};
  argv.insert(argv.end(), args.begin(), args.end());
  return runProgram(argv, work.string());
}

}  // namespace

TEST_CASE("stlio-run --help documents every option") {
  const fs::path work = fs::path(STLIO_TEST_DATA_DIR) / "run_cli_help";
  const ProgramResult r = stlioRun({"--help"}, work);
  CHECK(r.exit_code == 0);
  for (const char* option : {"BAG", "--config", "--out", "--imu-topic", "--points-topic", "--poses",
                             "--frame-period", "--quiet", "trajectory.tum", "outputs.bag",
                             "static_map.pcd", "timing.csv", "summary.json", "Exit status"})
    CHECK_THAT(r.out, Catch::Contains(option));
}

TEST_CASE("stlio-run usage errors exit with 2") {
  const fs::path work = fs::path(STLIO_TEST_DATA_DIR) / "run_cli_usage";
  CHECK(stlioRun({}, work).exit_code == 2);
  CHECK(stlioRun({"x.bag", "--out", "o"}, work).exit_code == 2);  // no --config
  CHECK(stlioRun({"x.bag", "--config", "c.yaml", "--out", "o", "--bogus"}, work).exit_code == 2);
}

TEST_CASE("stlio-run failures exit with 1 and say why") {
  const fs::path work = fs::path(STLIO_TEST_DATA_DIR) / "run_cli_failures";
  const std::string config = sensorConfig("vlp16");
  const fs::path out = work / "out";

  ProgramResult r =
      stlioRun({(work / "missing.bag").string(), "--config", config, "--out", out.string()}, work);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("no such bag file") && Catch::Contains("missing.bag"));

  fs::create_directories(work);
  const fs::path bad_config = work / "bad.yaml";
  std::ofstream(bad_config) << "preprocess:\n  min_rang: 1\n";
  r = stlioRun({"x.bag", "--config", bad_config.string(), "--out", out.string()}, work);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("preprocess.min_rang") && Catch::Contains("unknown key"));

  const std::string bag = simulate((work / "sim_dir").string(), "vlp16", 0.5);
  r = stlioRun({bag, "--config", config, "--out", out.string(), "--imu-topic", "/imu"}, work);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("no topic '/imu'") && Catch::Contains("/imu/data"));

  std::ofstream(work / "a_file") << "x";
  r = stlioRun({bag, "--config", config, "--out", (work / "a_file").string()}, work);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("not a folder"));
}

TEST_CASE("stlio-run writes the folder and exits 0") {
  const fs::path work = fs::path(STLIO_TEST_DATA_DIR) / "run_cli_ok";
  const std::string bag = simulate((work / "sim_dir").string(), "vlp16", 3.0);
  const fs::path out = work / "new" / "out";  // parents created
  const ProgramResult r =
      stlioRun({bag, "--config", sensorConfig("vlp16"), "--out", out.string(), "--quiet"}, work);
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());  // --quiet, and not a terminal: no bar, no notes
  for (const char* f : {"trajectory.tum", "outputs.bag", "timing.csv", "summary.json"})
    CHECK(fs::is_regular_file(out / f));
}
