// stlio-run with poses given from outside: --poses gt.tum (no estimator) and a folder of
// benchmark frames. The static map and its deltas as the runner writes them.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "run_test_data.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/runner.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using namespace stlio::run::test;

namespace {

run::RunOptions options(const std::string& input, const fs::path& out) {
  run::RunOptions o;
  o.bag = input;
  o.config_path = sensorConfig("vlp16");
  o.out_dir = out.string();
  return o;
}

// The pose of `track` at t, linearly between its two neighbours (positions only).
Eigen::Vector3d positionAt(const std::vector<io::StampedPose>& track, double t) {
  for (size_t k = 1; k < track.size(); ++k) {
    if (track[k].time < t) continue;
    const double s = (t - track[k - 1].time) / (track[k].time - track[k - 1].time);
    return (1 - s) * track[k - 1].position + s * track[k].position;
  }
  return track.back().position;
}

}  // namespace

TEST_CASE("given poses (--poses) are the trajectory, and the static map is rebuilt exactly") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_given_poses";
  const std::string bag = simulate(dir.string(), "vlp16", 4.0);
  const std::string gt = (dir / "sim" / "gt.tum").string();
  run::RunOptions o = options(bag, dir / "out");
  o.poses_path = gt;
  const run::RunSummary s = run::runBag(o);
  CHECK(s.error.empty());
  CHECK(s.poses_file == gt);
  CHECK(s.scans_with_pose == s.scans_in);
  const auto truth = io::readTum(gt);
  const auto est = io::readTum((dir / "out" / "trajectory.tum").string());
  REQUIRE(est.size() == s.scans_in);
  double worst = 0;
  for (const io::StampedPose& p : est)
    worst = std::max(worst, (p.position - positionAt(truth, p.time)).norm());
  CHECK(worst < 1e-6);

  CHECK(s.static_map.written);
  CHECK(s.static_map.points > 10000);
  CHECK(s.static_map.version == s.scans_with_pose);
  CHECK(s.static_map.replica_identical);
  const io::PcdCloud map = io::readPcd((dir / "out" / "static_map.pcd").string());
  CHECK(map.points.size() == s.static_map.points);
  // Moving walkers are in the scene: some points were confirmed DYNAMIC and regions cleared.
  CHECK(s.label_counts[kDynamic] > 0);
  CHECK(s.static_map.removed_regions > 0);

  // Deterministic: the same input gives the same map, byte for byte.
  o.out_dir = (dir / "out2").string();
  run::runBag(o);
  CHECK(slurp((dir / "out" / "static_map.pcd").string()) ==
        slurp((dir / "out2" / "static_map.pcd").string()));
  CHECK(slurp((dir / "out" / "outputs.bag").string()) ==
        slurp((dir / "out2" / "outputs.bag").string()));
}

TEST_CASE("given poses: scans they do not cover get no pose, a bad file is an error") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_given_poses_partial";
  const std::string bag = simulate(dir.string(), "vlp16", 3.0);
  auto truth = io::readTum((dir / "sim" / "gt.tum").string());
  const double cut = truth.front().time + 2.0;
  std::vector<io::StampedPose> half;
  for (const io::StampedPose& p : truth)
    if (p.time <= cut) half.push_back(p);
  const fs::path half_file = dir / "half.tum";
  io::writeTum(half_file.string(), half);
  run::RunOptions o = options(bag, dir / "out");
  o.poses_path = half_file.string();
  const run::RunSummary s = run::runBag(o);
  CHECK(s.error.empty());
  CHECK(s.scans_without_pose > 0);
  CHECK(s.scans_with_pose > 0);
  CHECK(s.scans_with_pose + s.scans_without_pose == s.scans_in);
  CHECK_THAT(s.last_message, Catch::Contains("do not cover the scan"));
  CHECK(s.static_map.replica_identical);

  const fs::path bad = dir / "bad.tum";
  std::ofstream(bad) << "1700000000 0 0 0 0 0 0 1\n1699999999 0 0 0 0 0 0 1\n";
  o.poses_path = bad.string();
  o.out_dir = (dir / "out_bad").string();
  CHECK_THROWS_WITH(run::runBag(o), Catch::Contains("--poses") && Catch::Contains("bad.tum") &&
                                        Catch::Contains("does not follow"));
  CHECK_FALSE(fs::exists(dir / "out_bad" / "summary.json"));
}

TEST_CASE("benchmark frames in, the cleaned static map out") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_benchmark_frames";
  simulateWithFrames(dir.string(), "vlp16", 3.0);
  const fs::path sim = dir / "sim";
  size_t frames = 0;
  for (const auto& e : fs::directory_iterator(sim / "pcd"))
    frames += e.path().extension() == ".pcd";
  REQUIRE(frames > 10);
  const run::RunSummary s = run::runBag(options(sim.string(), dir / "out"));
  CHECK(s.error.empty());
  CHECK(s.input_kind == "benchmark_frames");
  CHECK(s.scans_in == frames);
  CHECK(s.scans_with_pose == frames);
  CHECK(s.static_map.replica_identical);
  // Every frame point is labelled; the map holds most of the static world at point level.
  uint64_t labelled = 0;
  for (uint64_t c : s.label_counts) labelled += c;
  const io::PcdCloud gt = io::readPcd((sim / "gt_cloud.pcd").string());
  CHECK(labelled == gt.points.size());
  const io::PcdCloud map = io::readPcd((dir / "out" / "static_map.pcd").string());
  CHECK(map.points.size() > gt.points.size() / 20);

  // A folder without frames is refused before anything is written.
  fs::create_directories(dir / "empty");
  CHECK_THROWS_WITH(run::runBag(options((dir / "empty").string(), dir / "out_empty")),
                    Catch::Contains("no .pcd frames"));

  // Flat layout: the numbered frames beside gt_cloud.pcd, which is not taken for a frame.
  const fs::path flat = dir / "flat";
  fs::create_directories(flat);
  for (const char* name : {"000000.pcd", "000001.pcd", "000002.pcd"})
    fs::copy_file(sim / "pcd" / name, flat / name);
  fs::copy_file(sim / "gt_cloud.pcd", flat / "gt_cloud.pcd");
  const run::RunSummary f = run::runBag(options(flat.string(), dir / "out_flat"));
  CHECK(f.scans_in == 3);

  // A frame without a VIEWPOINT cannot be placed: an error naming it.
  const fs::path bare = dir / "bare";
  fs::create_directories(bare);
  io::writePcd((bare / "000000.pcd").string(), {{1, 2, 3, 0}});
  std::string text = slurp((bare / "000000.pcd").string());
  const size_t at = text.find("VIEWPOINT");
  REQUIRE(at != std::string::npos);
  text.erase(at, text.find('\n', at) - at + 1);
  std::ofstream((bare / "000000.pcd").string(), std::ios::binary | std::ios::trunc) << text;
  CHECK_THROWS_WITH(run::runBag(options(bare.string(), dir / "out_bare")),
                    Catch::Contains("000000.pcd") && Catch::Contains("no VIEWPOINT"));
}

TEST_CASE("given poses: a bag without IMU is accepted") {
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "run_given_poses_no_imu";
  const std::string bag = simulate(dir.string(), "vlp16", 3.0);
  const std::string lidar_only = (dir / "lidar_only.bag").string();
  {
    io::BagWriter out(lidar_only);
    io::BagHandlers h;
    h.cloud = [&](const std::string& topic, int64_t t, const io::PointCloud2Message& m) {
      out.write(topic, t, m);
    };
    io::BagReader(bag).read({"/velodyne_points"}, h);
  }
  run::RunOptions o = options(lidar_only, dir / "out");
  CHECK_THROWS_WITH(run::runBag(o), Catch::Contains("IMU"));  // the estimator needs it
  o.poses_path = (dir / "sim" / "gt.tum").string();
  const run::RunSummary s = run::runBag(o);
  CHECK(s.error.empty());
  CHECK(s.imu_samples == 0);
  CHECK(s.scans_with_pose == s.scans_in);
  CHECK(s.scans_in > 20);
}
