// A cloud that cannot be decoded is reported with its stamp, counted, and still appears in
// outputs.bag with all its points FILTERED; a bag without one decodable cloud fails the run but
// still writes the folder with the reason in summary.json. The rest of stliod's input checks run
// in stlio-run too: the bad samples they refuse change nothing else.
#include <algorithm>
#include <catch2/catch.hpp>

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_test_data.hpp"
#include "stlio/core/lio.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/cloud_layout.hpp"
#include "stlio/run/runner.hpp"
#include "stlio/run/timing_csv.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using namespace stlio::run::test;

namespace {

// Copies `in` to `out`, renaming the `time` field of the clouds whose index `breaks` selects, so
// that the configured `time` convention cannot decode them.
void writeBroken(const std::string& in, const std::string& out,
                 const std::function<bool(size_t)>& breaks) {
  io::BagWriter writer(out);
  size_t index = 0;
  io::BagHandlers h;
  h.imu = [&](const std::string& t, int64_t ns, const io::ImuMessage& m) {
    writer.write(t, ns, m);
  };
  h.cloud = [&](const std::string& t, int64_t ns, const io::PointCloud2Message& m) {
    io::PointCloud2Message copy = m;
    if (breaks(index++)) {
      for (io::PointField& f : copy.fields) {
        if (f.name == "time") f.name = "tiem";
      }
    }
    writer.write(t, ns, copy);
  };
  io::BagReader(in).read({}, h);
  writer.close();
}

run::RunSummary runInto(const std::string& bag, const fs::path& out, std::ostream* log) {
  run::RunOptions o;
  o.bag = bag;
  o.config_path = sensorConfig("vlp16");  // time_convention: time
  o.out_dir = out.string();
  o.log = log;
  return run::runBag(o);
}

}  // namespace

TEST_CASE("an undecodable cloud is reported, counted and written all FILTERED") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_decode_error";
  const std::string good = simulate(dir.string(), "vlp16", 3.0);
  const std::string bad = (dir / "broken.bag").string();
  writeBroken(good, bad, [](size_t i) { return i == 25; });

  std::ostringstream log;
  const run::RunSummary s = runInto(bad, dir / "out", &log);
  CHECK(s.error.empty());
  CHECK(s.decode_errors == 1);
  CHECK(s.scans_in == 30);
  CHECK(s.scans_processed == 29);
  const auto inputs = readInputClouds(good);
  const auto labels = readLabelClouds((dir / "out" / "outputs.bag").string());
  REQUIRE(labels.size() == 30);
  const int64_t stamp = inputs[25].stamp_ns;
  CHECK_THAT(log.str(), Catch::Contains("cloud_malformed: cloud refused") &&
                            Catch::Contains(run::formatStamp(stamp)) && Catch::Contains("time"));
  CHECK(labels[25].header.stamp_ns == stamp);
  const io::CloudLayout layout(labels[25]);
  REQUIRE(layout.pointCount() * 3 == inputs[25].xyz.size());
  const io::FieldAccess label = *layout.field("label");
  const io::FieldAccess x = *layout.field("x");
  size_t not_filtered = 0, bad_x = 0;
  for (size_t i = 0; i < layout.pointCount(); ++i) {
    not_filtered += label.asInt64(layout.point(i)) != kFiltered;
    bad_x += x.asFloat(layout.point(i)) != inputs[25].xyz[3 * i];
  }
  CHECK(not_filtered == 0);
  CHECK(bad_x == 0);
  const auto timing = lines((dir / "out" / "timing.csv").string());
  REQUIRE(timing.size() == 31);
  CHECK_THAT(timing[26],
             Catch::StartsWith(run::formatStamp(stamp)) && Catch::EndsWith("decode_error"));
  // Every row, processed or not, has the header's columns.
  const auto fields = [](const std::string& row) {
    return std::count(row.begin(), row.end(), ',');
  };
  for (const std::string& row : timing) CHECK(fields(row) == fields(timing[0]));
  const auto json = nlohmann::json::parse(slurp((dir / "out" / "summary.json").string()));
  CHECK(json["scans"]["decode_errors"] == 1);
  CHECK(json["scans"]["rejected"] == 1);
  CHECK(json["input_issues"]["cloud_malformed"] == 1);
}

TEST_CASE("no decodable cloud: the run fails with the reason, the folder is still written") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_all_broken";
  const std::string good = simulate(dir.string(), "vlp16", 1.5);
  const std::string bad = (dir / "broken.bag").string();
  writeBroken(good, bad, [](size_t) { return true; });

  std::ostringstream log;
  const run::RunSummary s = runInto(bad, dir / "out", &log);
  CHECK_THAT(s.error, Catch::Contains("none of the 15 point clouds could be decoded"));
  // Rate limited: 5 reports in full, the rest held back (recording time < 10 s).
  size_t reports = 0;
  for (size_t at = 0;
       (at = log.str().find("cloud_malformed: cloud refused", at)) != std::string::npos; ++at)
    ++reports;
  CHECK(reports == 5);
  CHECK_THAT(log.str(), Catch::Contains("10 more held back"));
  const auto json = nlohmann::json::parse(slurp((dir / "out" / "summary.json").string()));
  CHECK(json["status"] == "error");
  CHECK(json["labels"]["FILTERED"] > 0);
  CHECK(readLabelClouds((dir / "out" / "outputs.bag").string()).size() == 15);
}

TEST_CASE("stlio-run refuses what stliod refuses: repeated clouds, NaN and backward IMU samples") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_input_checks";
  const std::string good = simulate(dir.string(), "vlp16", 3.0);
  const std::string bad = (dir / "bad.bag").string();
  {
    io::BagWriter writer(bad);
    size_t clouds = 0, imu = 0;
    io::ImuMessage last_imu;
    io::BagHandlers h;
    h.imu = [&](const std::string& t, int64_t ns, const io::ImuMessage& m) {
      writer.write(t, ns, m);
      if (++imu == 300) {  // then a NaN sample, and the previous sample again
        io::ImuMessage nan = m;
        nan.header.stamp_ns += 1'000'000;
        nan.angular_velocity.x() = std::numeric_limits<double>::quiet_NaN();
        writer.write(t, ns, nan);
        writer.write(t, ns, last_imu);
      }
      last_imu = m;
    };
    h.cloud = [&](const std::string& t, int64_t ns, const io::PointCloud2Message& m) {
      writer.write(t, ns, m);
      if (++clouds == 12) writer.write(t, ns, m);  // the same cloud twice
    };
    io::BagReader(good).read({}, h);
    writer.close();
  }
  std::ostringstream log;
  const run::RunSummary clean = runInto(good, dir / "clean", nullptr);
  const run::RunSummary s = runInto(bad, dir / "out", &log);
  REQUIRE(clean.error.empty());
  REQUIRE(s.error.empty());
  CHECK(s.scans_in == clean.scans_in + 1);
  CHECK(s.scans_rejected == 1);
  CHECK(s.imu_rejected == 2);
  CHECK(clean.scans_rejected == 0);
  CHECK(clean.imu_rejected == 0);
  CHECK(clean.input_issues.empty());
  using Kinds = std::vector<std::pair<std::string, uint64_t>>;
  CHECK(s.input_issues ==
        Kinds{{"cloud_stamp_repeated", 1}, {"imu_non_finite", 1}, {"imu_stamp_backwards", 1}});
  CHECK_THAT(log.str(), Catch::Contains("cloud_stamp_repeated: cloud refused") &&
                            Catch::Contains("imu_non_finite: IMU sample refused"));
  // The estimator never saw the bad samples: the same trajectory, byte for byte.
  CHECK(slurp((dir / "out" / "trajectory.tum").string()) ==
        slurp((dir / "clean" / "trajectory.tum").string()));
  // The repeated cloud is in outputs.bag, all FILTERED, right after the original.
  const auto labels = readLabelClouds((dir / "out" / "outputs.bag").string());
  REQUIRE(labels.size() == s.scans_in);
  CHECK(labels[12].header.stamp_ns == labels[11].header.stamp_ns);
  const io::CloudLayout layout(labels[12]);
  const io::FieldAccess label = *layout.field("label");
  size_t not_filtered = 0;
  for (size_t i = 0; i < layout.pointCount(); ++i)
    not_filtered += label.asInt64(layout.point(i)) != kFiltered;
  CHECK(not_filtered == 0);
  const auto json = nlohmann::json::parse(slurp((dir / "out" / "summary.json").string()));
  CHECK(json["scans"]["rejected"] == 1);
  CHECK(json["imu"]["rejected"] == 2);
  CHECK(json["input_issues"]["imu_stamp_backwards"] == 1);
}
