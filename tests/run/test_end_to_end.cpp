// stlio-run end to end on a few seconds of simulated data: the output folder is complete, every
// input scan has its labels message with the input's stamp, points and exact coordinates, and
// two runs give byte-identical trajectory.tum and outputs.bag.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_test_data.hpp"
#include "stlio/core/lio.hpp"
#include "stlio/io/cloud_layout.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/runner.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using namespace stlio::run::test;

namespace {

run::RunSummary runInto(const std::string& bag, const std::string& model, const fs::path& out,
                        std::ostream* log = nullptr) {
  run::RunOptions o;
  o.bag = bag;
  o.config_path = sensorConfig(model);
  o.out_dir = out.string();
  o.log = log;
  return run::runBag(o);
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Checks one run folder against its input; returns the number of labels messages.
void checkFolder(const std::string& input_bag, const fs::path& out, const run::RunSummary& s) {
  for (const char* f :
       {"trajectory.tum", "outputs.bag", "static_map.pcd", "timing.csv", "summary.json"})
    CHECK(fs::is_regular_file(out / f));
  for (const auto& entry : fs::directory_iterator(out)) CHECK(entry.path().extension() != ".part");

  const std::vector<InputCloud> inputs = readInputClouds(input_bag);
  const auto labels = readLabelClouds((out / "outputs.bag").string());
  REQUIRE(labels.size() == inputs.size());
  CHECK(s.scans_in == inputs.size());
  size_t bad_xyz = 0, bad_label = 0;
  for (size_t k = 0; k < inputs.size(); ++k) {
    const InputCloud& in = inputs[k];
    const io::PointCloud2Message& l = labels[k];
    CHECK(l.header.stamp_ns == in.stamp_ns);
    CHECK(l.header.frame_id == in.frame_id);
    const io::CloudLayout layout(l);
    REQUIRE(layout.pointCount() * 3 == in.xyz.size());
    const io::FieldAccess x = *layout.field("x"), y = *layout.field("y"), z = *layout.field("z");
    const io::FieldAccess label = *layout.field("label");
    for (size_t i = 0; i < layout.pointCount(); ++i) {
      const uint8_t* p = layout.point(i);
      bad_xyz += !sameBits(x.asFloat(p), in.xyz[3 * i]) ||
                 !sameBits(y.asFloat(p), in.xyz[3 * i + 1]) ||
                 !sameBits(z.asFloat(p), in.xyz[3 * i + 2]);
      const int64_t v = label.asInt64(p);
      // Every label within the contract; a point without coordinates can only be FILTERED.
      const bool finite = std::isfinite(in.xyz[3 * i]) && std::isfinite(in.xyz[3 * i + 1]) &&
                          std::isfinite(in.xyz[3 * i + 2]);
      bad_label += v < kStatic || v > kFiltered || (!finite && v != kFiltered);
    }
  }
  CHECK(bad_xyz == 0);
  CHECK(bad_label == 0);

  const auto tum = io::readTum((out / "trajectory.tum").string());
  CHECK(tum.size() == s.scans_with_pose);
  CHECK(s.scans_with_pose + s.scans_without_pose == s.scans_processed);
  CHECK(s.scans_processed + s.decode_errors == s.scans_in);
  const auto odom = readOdometry((out / "outputs.bag").string());
  REQUIRE(odom.size() == tum.size());
  for (size_t k = 0; k < odom.size(); ++k) {
    CHECK(odom[k].header.stamp_ns == Approx(tum[k].time * 1e9).margin(1e3));
    CHECK(odom[k].position.isApprox(tum[k].position));
  }
  CHECK(lines((out / "timing.csv").string()).size() == s.scans_in + 1);

  const auto json = nlohmann::json::parse(slurp((out / "summary.json").string()));
  CHECK(json["scans"]["in"] == s.scans_in);
  CHECK(json["scans"]["with_pose"] == s.scans_with_pose);
  CHECK(json["topics"]["points"] == s.topics.points);
  CHECK(json["status"] == (s.error.empty() ? "ok" : "error"));
}

}  // namespace

TEST_CASE("stlio-run on simulated VLP-16 data: complete, exact, deterministic") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_e2e_vlp16";
  const std::string bag = simulate(dir.string(), "vlp16", 4.0);
  std::ostringstream log;
  const run::RunSummary a = runInto(bag, "vlp16", dir / "out_a", &log);
  INFO(log.str());
  CHECK(a.error.empty());
  CHECK(a.topics.imu == "/imu/data");
  CHECK(a.topics.points == "/velodyne_points");
  CHECK(a.scans_in == 40);
  CHECK(a.decode_errors == 0);
  CHECK(a.scans_with_pose > 20);  // initialised within the 2 s stationary start
  CHECK(a.accel_check.evaluated);
  CHECK(a.accel_check.consistent);
  checkFolder(bag, dir / "out_a", a);

  const run::RunSummary b = runInto(bag, "vlp16", dir / "out_b");
  for (const char* f : {"trajectory.tum", "outputs.bag"}) {
    INFO(f);
    CHECK(slurp((dir / "out_a" / f).string()) == slurp((dir / "out_b" / f).string()));
  }
}

TEST_CASE("stlio-run on simulated Livox Mid-360 CustomMsg data, IMU in g") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_e2e_mid360";
  const std::string bag = simulate(dir.string(), "mid360", 3.0);
  std::ostringstream log;
  const run::RunSummary s = runInto(bag, "mid360", dir / "out", &log);
  INFO(log.str());
  CHECK(s.error.empty());
  CHECK(s.topics.points_kind == run::CloudKind::kLivoxCustom);
  CHECK(s.accel_check.consistent);
  CHECK(log.str().find("imu_accel_unit") == std::string::npos);
  checkFolder(bag, dir / "out", s);

  // The same recording with the unit configured as m/s^2: a start-up warning naming the key.
  std::string yaml = slurp(sensorConfig("mid360"));
  const std::string unit_line = "imu_accel_unit: g";
  REQUIRE(yaml.find(unit_line) != std::string::npos);
  yaml.replace(yaml.find(unit_line), unit_line.size(), "imu_accel_unit: m/s^2");
  const fs::path wrong = dir / "wrong_unit.yaml";
  std::ofstream(wrong) << yaml;
  run::RunOptions o;
  o.bag = bag;
  o.config_path = wrong.string();
  o.out_dir = (dir / "out_wrong_unit").string();
  std::ostringstream wrong_log;
  o.log = &wrong_log;
  const run::RunSummary w = run::runBag(o);
  CHECK_FALSE(w.accel_check.consistent);
  CHECK_THAT(wrong_log.str(), Catch::Contains("warning") && Catch::Contains("looks like g") &&
                                  Catch::Contains("input.imu_accel_unit"));
  CHECK_FALSE(w.warnings.empty());
}
