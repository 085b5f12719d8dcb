// stlio-eval end to end: the short form, explicit files, exit codes, JSON, plot.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval_test_files.hpp"
#include "run_program.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/io/tum.hpp"

namespace fs = std::filesystem;
using stlio::eval::test::runProgram;

namespace {

std::string program() { return STLIO_EVAL_PROGRAM; }

// A square loop, the estimate shifted by 2 m and with z offsets +a -a on alternate poses.
void writeTrajectories(const fs::path& gt, const fs::path& est, double a) {
  std::vector<stlio::io::StampedPose> g;
  std::vector<stlio::io::StampedPose> e;
  for (int k = 0; k < 40; ++k) {
    stlio::io::StampedPose p;
    p.time = 1700000000.0 + 0.1 * k;
    const double s = 2.0 * M_PI * k / 40.0;
    p.position = {10.0 * std::cos(s), 10.0 * std::sin(s), 0.0};
    g.push_back(p);
    p.time += 0.004;
    p.position += Eigen::Vector3d(2.0, 0.0, (k % 2 == 0) ? a : -a);
    e.push_back(p);
  }
  stlio::io::writeTum(gt.string(), g);
  stlio::io::writeTum(est.string(), e);
}

nlohmann::json lastJsonLine(const std::string& out) {
  const auto end = out.find_last_not_of('\n');
  const auto start = out.rfind('\n', end);
  return nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1));
}

struct Folders {
  fs::path root, sim, run;
};

// gt_labels.bag and outputs.bag with one scan each, at the trajectories' first stamp.
void writeLabelBags(const Folders& f, const std::vector<stlio::eval::test::LabelledPoint>& gt,
                    const std::vector<stlio::eval::test::LabelledPoint>& out) {
  const int64_t t = 1700000000LL * 1000000000LL;
  stlio::io::BagWriter gt_bag((f.sim / "gt_labels.bag").string());
  stlio::io::BagWriter out_bag((f.run / "outputs.bag").string());
  gt_bag.write("/gt/labels", t, stlio::eval::test::gtLabelCloud(t, gt));
  out_bag.write("/stlio/labels", t, stlio::eval::test::outputLabelCloud(t, out));
}

Folders makeFolders(const std::string& name) {
  Folders f;
  f.root = stlio::eval::test::freshDir(name);
  f.sim = f.root / "sim";
  f.run = f.root / "run";
  fs::create_directories(f.sim);
  fs::create_directories(f.run);
  return f;
}

}  // namespace

TEST_CASE("short form evaluates what is there and says what is absent") {
  const Folders f = makeFolders("cli_short");
  writeTrajectories(f.sim / "gt.tum", f.run / "trajectory.tum", 0.1);
  // The map pair too; no label bags.
  stlio::io::writePcd((f.sim / "gt_cloud.pcd").string(), {{0, 0, 0, 0}, {5, 0, 0, 1}});
  // The runner's map is in the estimate's frame: shifted by 2 m like the trajectory (the z
  // offsets average out in the Umeyama alignment).
  stlio::io::writePcd((f.run / "static_map.pcd").string(), {{2.01f, 0, 0, 0}});
  const std::string json_file = (f.root / "out.json").string();
  const auto r =
      runProgram({program(), f.sim.string(), f.run.string(), "--json", json_file}, f.root.string());
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("gt_labels.bag absent"));
  CHECK_THAT(r.out, Catch::Contains("ATE [m]"));
  const auto j = lastJsonLine(r.out);
  CHECK(j["trajectory"]["status"] == "ok");
  CHECK(j["trajectory"]["matched"] == 40);
  // The shift is absorbed; the alternating z offsets are not (their mean is 0 and they alternate
  // along the loop): every error is a.
  CHECK(j["trajectory"]["ate_m"]["rmse"].get<double>() == Approx(0.1).epsilon(1e-6));
  CHECK(j["labels"]["status"] == "skipped");
  CHECK(j["map"]["status"] == "ok");
  CHECK(j["map"]["sa"].get<double>() == Approx(1.0));
  CHECK(j["map"]["da"].get<double>() == Approx(1.0));
  CHECK(j["map"]["alignment"] == "umeyama");
  std::ifstream in(json_file);
  std::string file_line;
  std::getline(in, file_line);
  CHECK(nlohmann::json::parse(file_line) == j);

  // Scored where it is, the map misses the static point by 2 m.
  const auto raw =
      runProgram({program(), f.sim.string(), f.run.string(), "--map-no-align"}, f.root.string());
  const auto k = lastJsonLine(raw.out);
  CHECK(k["map"]["alignment"] == "none");
  CHECK(k["map"]["sa"].get<double>() == Approx(0.0));
}

TEST_CASE("on a straight path the map is placed by the first poses") {
  const Folders f = makeFolders("cli_straight_map");
  // The estimate's frame: the ground truth's turned 90 deg about z and shifted.
  Eigen::Isometry3d est_T_gt = Eigen::Isometry3d::Identity();
  est_T_gt.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  est_T_gt.translation() = Eigen::Vector3d(1, 2, 0.5);
  std::vector<stlio::io::StampedPose> g, e;
  for (int k = 0; k < 40; ++k) {
    stlio::io::StampedPose p;
    p.time = 1700000000.0 + 0.1 * k;
    p.position = {0.5 * k, 0.0, 0.0};
    g.push_back(p);
    p.position = est_T_gt * p.position;
    p.orientation = Eigen::Quaterniond(est_T_gt.linear());
    e.push_back(p);
  }
  stlio::io::writeTum((f.sim / "gt.tum").string(), g);
  stlio::io::writeTum((f.run / "trajectory.tum").string(), e);
  const Eigen::Vector3d wall(3, 4, 1), car(6, -2, 0);
  stlio::io::writePcd((f.sim / "gt_cloud.pcd").string(),
                      {{float(wall.x()), float(wall.y()), float(wall.z()), 0},
                       {float(car.x()), float(car.y()), float(car.z()), 1}});
  const Eigen::Vector3f w = (est_T_gt * wall).cast<float>();
  stlio::io::writePcd((f.run / "static_map.pcd").string(), {{w.x(), w.y(), w.z(), 0}});
  const auto r = runProgram({program(), f.sim.string(), f.run.string()}, f.root.string());
  INFO(r.out << r.err);
  const auto j = lastJsonLine(r.out);
  CHECK(j["trajectory"]["alignment_degenerate"] == true);
  CHECK(j["map"]["alignment"] == "first_pose");
  CHECK(j["map"]["sa"].get<double>() == Approx(1.0));
  CHECK(j["map"]["da"].get<double>() == Approx(1.0));
}

TEST_CASE("exit codes: 2 for usage errors, 1 for missing files and failures") {
  const Folders f = makeFolders("cli_codes");
  const std::string work = f.root.string();
  CHECK(runProgram({program()}, work).exit_code == 2);
  CHECK(runProgram({program(), "--gt", "a.tum"}, work).exit_code == 2);
  CHECK(runProgram({program(), "--max-dt", "-1", "--gt", "a", "--est", "b"}, work).exit_code == 2);
  CHECK(runProgram({program(), f.sim.string()}, work).exit_code == 2);
  CHECK(runProgram({program(), "--help"}, work).exit_code == 0);

  const auto missing = runProgram(
      {program(), "--gt", (f.sim / "nope.tum").string(), "--est", (f.run / "x.tum").string()},
      work);
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.err, Catch::Contains("no such file") && Catch::Contains("nope.tum"));
  CHECK(lastJsonLine(missing.out)["trajectory"]["status"] == "error");

  // Empty folders: nothing to evaluate is a failure, each part told absent.
  const auto empty = runProgram({program(), f.sim.string(), f.run.string()}, work);
  CHECK(empty.exit_code == 1);
  CHECK_THAT(empty.out, Catch::Contains("gt.tum absent"));

  // Different time bases: the error names both files and their time ranges.
  writeTrajectories(f.sim / "gt.tum", f.run / "trajectory.tum", 0.0);
  std::vector<stlio::io::StampedPose> shifted =
      stlio::io::readTum((f.run / "trajectory.tum").string());
  for (auto& p : shifted) p.time -= 1700000000.0;
  stlio::io::writeTum((f.run / "trajectory.tum").string(), shifted);
  const auto base = runProgram({program(), f.sim.string(), f.run.string()}, work);
  CHECK(base.exit_code == 1);
  CHECK_THAT(base.err, Catch::Contains("trajectory.tum (40 poses, t = 0.004000 .. 3.904000 s)"));
  CHECK_THAT(base.err, Catch::Contains("gt.tum (40 poses, t = 1700000000.000000"));
}

TEST_CASE("labels through the CLI, and a plot, or a warning without gnuplot") {
  const Folders f = makeFolders("cli_labels_plot");
  writeTrajectories(f.sim / "gt.tum", f.run / "trajectory.tum", 0.05);
  writeLabelBags(f, {{0, 0, 0, 0, 0}, {1, 0, 0, 1, 4}, {2, 0, 0, 3, 0}},
                 {{0, 0, 0, 0, 0}, {1, 0, 0, 1, 0}, {2, 0, 0, 3, 0}});
  const std::string png = (f.root / "plot.png").string();
  const auto r =
      runProgram({program(), f.sim.string(), f.run.string(), "--plot", png}, f.root.string());
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  const auto j = lastJsonLine(r.out);
  CHECK(j["labels"]["status"] == "ok");
  CHECK(j["labels"]["sa"] == 1.0);
  CHECK(j["labels"]["da"] == 1.0);
  CHECK(j["labels"]["excluded_filtered"] == 1);
  CHECK(j["labels"]["objects"][0]["id"] == 4);
  if (j["warnings"].empty()) {
    // gnuplot is installed by tools/setup.sh: a PNG must be there.
    std::ifstream in(png, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    CHECK(std::string(magic + 1, 3) == "PNG");
  }

  // Without gnuplot on PATH: a warning, no plot, still exit 0.
  const std::string png2 = (f.root / "plot2.png").string();
  const auto no_gnuplot = runProgram({program(), f.sim.string(), f.run.string(), "--plot", png2},
                                     f.root.string(), (f.root / "empty-path").string());
  CHECK(no_gnuplot.exit_code == 0);
  CHECK_THAT(no_gnuplot.err, Catch::Contains("gnuplot not found"));
  CHECK_FALSE(fs::exists(png2));
}

TEST_CASE("registration-level label figures in the table and the JSON, null when undefined") {
  const Folders f = makeFolders("cli_registration_level");
  writeTrajectories(f.sim / "gt.tum", f.run / "trajectory.tum", 0.05);
  // GT static: STATIC, DYNAMIC, UNRELIABLE, UNRELIABLE; GT dynamic: UNRELIABLE only.
  writeLabelBags(
      f, {{0, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, {2, 0, 0, 0, 0}, {3, 0, 0, 0, 0}, {4, 0, 0, 1, 2}},
      {{0, 0, 0, 0, 0}, {1, 0, 0, 1, 0}, {2, 0, 0, 2, 0}, {3, 0, 0, 2, 0}, {4, 0, 0, 2, 0}});
  const auto r = runProgram({program(), f.sim.string(), f.run.string()}, f.root.string());
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("registration-level"));
  CHECK_THAT(r.out, Catch::Contains("supported recall") && Catch::Contains("n/a"));
  CHECK_THAT(r.out, Catch::Contains("false exclusion") && Catch::Contains("25.00 %"));
  const auto j = lastJsonLine(r.out)["labels"];
  CHECK(j["supported_recall"].is_null());
  CHECK(j["false_exclusion"].get<double>() == Approx(0.25));
  CHECK(j["unreliable_share_static"].get<double>() == Approx(0.5));
  CHECK(j["unreliable_share_dynamic"].get<double>() == Approx(1.0));
  // The point-wise keys are still there, unchanged.
  CHECK(j["sa"].get<double>() == Approx(0.75));
  CHECK(j["da"].get<double>() == Approx(0.0));
  CHECK(j["unreliable_share"].get<double>() == Approx(0.6));
}
