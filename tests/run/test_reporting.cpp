// The runner's reporting pieces: rate-limited error lines, the progress bar's redraw rate, the
// accelerometer unit watch, and the .part files of the output folder.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "stlio/run/accel_unit_watch.hpp"
#include "stlio/run/error_log.hpp"
#include "stlio/run/output_folder.hpp"
#include "stlio/run/progress_bar.hpp"
#include "stlio/run/run_summary.hpp"

namespace fs = std::filesystem;
using namespace stlio;

TEST_CASE("recurring errors: a burst in full, then one per interval of recording time") {
  run::RateLimitedLog log(3, 10'000'000'000);
  int lines = 0;
  for (int i = 0; i < 100; ++i) {  // one per 0.1 s of recording for 10 s
    if (log.report(int64_t{1'000'000'000} + i * int64_t{100'000'000}, "bad cloud")) ++lines;
  }
  CHECK(log.count() == 100);
  CHECK(lines == 3);  // the burst; the interval has not passed yet
  const auto next = log.report(int64_t{12'000'000'000}, "bad cloud");
  REQUIRE(next);
  CHECK_THAT(*next, Catch::Contains("stamp 12.000000000") && Catch::Contains("97 similar"));
  CHECK_FALSE(log.finish());
}

TEST_CASE("the progress bar redraws once per percent") {
  std::FILE* out = std::tmpfile();
  REQUIRE(out != nullptr);
  run::ProgressBar bar(out, 5000);
  for (uint64_t i = 0; i <= 5000; ++i) bar.update(i, i / 10);
  bar.finish();
  std::rewind(out);
  int redraws = 0;
  for (int c; (c = std::fgetc(out)) != EOF;) redraws += c == '\r';
  std::fclose(out);
  CHECK(redraws == 101);

  run::ProgressBar off(nullptr, 10);  // disabled: nothing to draw on, nothing crashes
  off.update(5, 1);
  off.finish();
}

TEST_CASE("the accelerometer unit is checked once the window is covered") {
  run::AccelUnitWatch watch(AccelUnit::kMetersPerSecondSquared, 1.0);
  std::optional<AccelUnitCheck> check;
  int samples = 0;
  for (int i = 0; i < 400 && !check; ++i, ++samples) {
    ImuSample s;
    s.time = 100 + 0.005 * i;
    s.linear_acceleration = Eigen::Vector3d(0, 0, 1.0);  // a still IMU reporting g
    check = watch.add(s);
  }
  REQUIRE(check);
  CHECK(samples == 201);
  CHECK(check->evaluated);
  CHECK_FALSE(check->consistent);
  CHECK_FALSE(watch.finish());  // once only
}

TEST_CASE("output files stay .part until commit, an uncommitted run leaves none") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_output_folder" / "a" / "b";
  fs::remove_all(dir.parent_path().parent_path());
  {
    run::OutputFolder folder(dir.string());  // parents created
    std::ofstream(folder.partPath("x.txt")) << "x";
    CHECK(fs::exists(dir / "x.txt.part"));
  }
  CHECK_FALSE(fs::exists(dir / "x.txt.part"));
  CHECK_FALSE(fs::exists(dir / "x.txt"));
  run::OutputFolder folder(dir.string());
  std::ofstream(folder.partPath("x.txt")) << "x";
  folder.commit();
  CHECK(fs::exists(dir / "x.txt"));
  CHECK_FALSE(fs::exists(dir / "x.txt.part"));
  CHECK_THROWS_WITH(run::OutputFolder((dir / "x.txt").string()), Catch::Contains("not a folder"));
}

TEST_CASE("percentiles are nearest-rank") {
  CHECK(run::percentile({}, 50) == 0);
  CHECK(run::percentile({3, 1, 2}, 50) == 2);
  CHECK(run::percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 95) == 10);
  CHECK(run::percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 50) == 5);
}
