// End-to-end checks of stlio-sim's output through our own readers: every static point, put back
// in the world with the ground-truth pose at its own time and the extrinsic, lies on the scene.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "stlio/io/bag.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/sim/scenario.hpp"
#include "stlio/sim/simulator.hpp"
#include "stlio/sim/trajectory.hpp"

namespace fs = std::filesystem;
using namespace stlio;

namespace {

std::string scenarioYaml(const std::string& model, const std::string& format, double noise) {
  std::string yaml = R"(
name: reprojection
seed: 5
duration: 2.0
sensor:
  model: )" + model + "\n";
  if (!format.empty()) yaml += "  format: " + format + "\n";
  yaml += "  range_noise: " + std::to_string(noise) + "\n  dropout: 0\n";
  yaml += R"(trajectory:
  motion: vehicle
  speed: 10
  acceleration: 8
  stationary_start: 0
  waypoints: [[0, 0], [100, 0]]
  loop: false
world:
  boxes:
    - {center: [15, 8, 3], size: [20, 4, 6]}
    - {center: [25, -9, 2], size: [30, 3, 4], yaw_deg: 10}
    - {center: [-8, 0, 2], size: [2, 10, 4]}
  cylinders:
    - {center: [10, -4], radius: 0.3, height: 5}
    - {center: [30, 4], radius: 0.5, height: 3}
objects:
  list:
    - {kind: car, path: [[40, -3], [-20, -3]], speed: 8, loop: false}
    - {kind: pedestrian, follow_sensor: {along: 6, lateral: 3}}
)";
  return yaml;
}

io::StampedPose interpolate(const std::vector<io::StampedPose>& gt, double t) {
  if (std::abs(t - gt.front().time) < 1e-6) return gt.front();
  auto it = std::lower_bound(gt.begin(), gt.end(), t,
                             [](const io::StampedPose& p, double v) { return p.time < v; });
  REQUIRE(it != gt.begin());
  REQUIRE(it != gt.end());
  const io::StampedPose& b = *it;
  const io::StampedPose& a = *(it - 1);
  const double f = (t - a.time) / (b.time - a.time);
  io::StampedPose p;
  p.time = t;
  p.position = (1 - f) * a.position + f * b.position;
  p.orientation = a.orientation.slerp(f, b.orientation);
  return p;
}

struct Decoded {
  std::vector<Scan> scans;
  std::vector<io::ImuMessage> imu;
  std::map<int64_t, io::PointCloud2Message> labels;  // by header stamp
};

Decoded readBack(const fs::path& dir) {
  Decoded d;
  io::BagHandlers h;
  h.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
    d.scans.push_back(io::decodePointCloud2(m, {}));
  };
  h.livox = [&](const std::string&, int64_t, const io::LivoxCustomMessage& m) {
    d.scans.push_back(io::decodeLivoxCustom(m));
  };
  h.imu = [&](const std::string&, int64_t, const io::ImuMessage& m) { d.imu.push_back(m); };
  io::BagReader((dir / "data.bag").string()).read({}, h);
  io::BagHandlers l;
  l.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& m) {
    d.labels[m.header.stamp_ns] = m;
  };
  io::BagReader((dir / "gt_labels.bag").string()).read({"/gt/labels"}, l);
  return d;
}

uint8_t labelOf(const io::PointCloud2Message& labels, uint32_t index) {
  return labels.data[index * labels.point_step + 12];
}
uint16_t objectOf(const io::PointCloud2Message& labels, uint32_t index) {
  uint16_t id;
  std::memcpy(&id, &labels.data[index * labels.point_step + 14], 2);
  return id;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST_CASE("simulated points re-projected with ground truth land on the scene") {
  const auto [model, format] = GENERATE(table<std::string, std::string>({
      {"vlp16", ""},
      {"hdl32e", ""},
      {"os1-64", ""},
      {"avia", ""},                   // livox_ros_driver/CustomMsg
      {"mid360", ""},                 // livox_ros_driver2/CustomMsg
      {"mid360", "livox_timestamp"},  // PointCloud2, absolute float64 time
      {"avia", "livox_offset_time"},  // PointCloud2, uint32 ns offsets
  }));
  INFO(model << " " << format);
  const std::string text = scenarioYaml(model, format, 0.0);
  const sim::Scenario sc = sim::parseScenario(text, "test");
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / ("sim_reproject_" + model + format);
  sim::SimOptions options;
  options.out_dir = dir.string();
  const sim::SimSummary summary = sim::runSimulation(sc, options);
  REQUIRE(summary.scans == 20);

  const Decoded d = readBack(dir);
  REQUIRE(d.scans.size() == 20);
  REQUIRE(d.imu.size() == summary.imu_samples);
  const double expected_g = sc.sensor.imu_in_g ? 1.0 : kStandardGravity;
  CHECK(d.imu.front().linear_acceleration.norm() == Approx(expected_g).epsilon(0.02));

  const auto gt = io::readTum((dir / "gt.tum").string());
  const sim::World world(sc.ground, sc.statics, sc.objects);
  const sim::Trajectory traj(sc.trajectory, sc.duration);
  double worst_static = 0, worst_dynamic = 0;
  size_t statics = 0, dynamics = 0, bad_labels = 0;
  for (const Scan& scan : d.scans) {
    REQUIRE(d.labels.count(scan.header_stamp_ns));
    const io::PointCloud2Message& labels = d.labels.at(scan.header_stamp_ns);
    REQUIRE(labels.width * labels.height == scan.input_point_count);
    CHECK(scan.end_time - scan.start_time < 0.1);
    for (const ScanPoint& p : scan.points) {
      const double t = scan.start_time + p.time;
      const io::StampedPose body = interpolate(gt, t);
      Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
      world_T_body.linear() = body.orientation.toRotationMatrix();
      world_T_body.translation() = body.position;
      const Eigen::Vector3d w =
          world_T_body * sc.sensor.body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z);
      const uint8_t label = labelOf(labels, p.index);
      const uint16_t id = objectOf(labels, p.index);
      if (label == 0 && id == 0) {
        worst_static = std::max(worst_static, world.staticDistance(w));
        ++statics;
      } else if (label == 1 && id >= 1 && id <= sc.objects.size()) {
        const sim::MovingObject& obj = sc.objects[id - 1];
        Eigen::Vector3d position;
        double yaw;
        obj.pose(t - sc.start_ns * 1e-9, traj, &position, &yaw);
        double dist;
        if (obj.shape == sim::ObjectShape::kBox) {
          sim::Box box{position + Eigen::Vector3d(0, 0, obj.size.z() / 2), obj.size / 2, yaw};
          dist = box.distance(w);
        } else {
          sim::Cylinder c{position.head<2>(), position.z(), position.z() + obj.size.z(),
                          obj.size.x() / 2};
          dist = c.distance(w);
        }
        worst_dynamic = std::max(worst_dynamic, dist);
        ++dynamics;
      } else {
        ++bad_labels;  // a finite point must be static (id 0) or dynamic with a valid id
      }
    }
  }
  CAPTURE(worst_static, worst_dynamic, statics, dynamics);
  CHECK(bad_labels == 0);
  CHECK(statics > 1000);
  CHECK(dynamics > 50);
  // Noise-free: the only errors are float32 coordinates and pose interpolation between 200 Hz
  // ground-truth samples (sub-millimetre); the bar is 2 cm.
  CHECK(worst_static < 0.02);
  CHECK(worst_dynamic < 0.02);

  // The benchmark frames are in the world frame and agree with the labels.
  const io::PcdCloud frame = io::readPcd((dir / "pcd" / "000005.pcd").string());
  CHECK_FALSE(frame.points.empty());
  const io::PcdCloud all = io::readPcd((dir / "gt_cloud.pcd").string());
  size_t labelled_dynamic = 0;
  for (const auto& p : all.points) labelled_dynamic += p.intensity == 1.0f;
  CHECK(labelled_dynamic == dynamics);
  CHECK(all.points.size() == statics + dynamics);
}

TEST_CASE("range noise shows up with its configured size") {
  const sim::Scenario sc = sim::parseScenario(scenarioYaml("vlp16", "", 0.03), "test");
  const fs::path dir = fs::path(STLIO_TEST_DATA_DIR) / "sim_noise";
  sim::SimOptions options;
  options.out_dir = dir.string();
  options.benchmark_frames = false;
  sim::runSimulation(sc, options);
  const Decoded d = readBack(dir);
  const auto gt = io::readTum((dir / "gt.tum").string());
  const sim::World world(sc.ground, sc.statics, sc.objects);
  double sum_sq = 0;
  size_t n = 0;
  for (const Scan& scan : d.scans) {
    const auto& labels = d.labels.at(scan.header_stamp_ns);
    for (const ScanPoint& p : scan.points) {
      if (labelOf(labels, p.index) != 0) continue;
      const io::StampedPose body = interpolate(gt, scan.start_time + p.time);
      const Eigen::Vector3d w =
          body.orientation * (sc.sensor.body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z)) +
          body.position;
      const double dist = world.staticDistance(w);
      sum_sq += dist * dist;
      ++n;
    }
  }
  // Distance to the surface is range noise times the incidence cosine: RMS a bit below sigma.
  const double rms = std::sqrt(sum_sq / n);
  CHECK(rms > 0.01);
  CHECK(rms < 0.035);
}

TEST_CASE("the simulator is deterministic by seed, whatever the thread count") {
  const std::string text = scenarioYaml("os1-64", "", 0.02);
  const sim::Scenario sc = sim::parseScenario(text, "test");
  const fs::path a = fs::path(STLIO_TEST_DATA_DIR) / "sim_det_a";
  const fs::path b = fs::path(STLIO_TEST_DATA_DIR) / "sim_det_b";
  sim::SimOptions options;
  options.out_dir = a.string();
  options.threads = 1;
  sim::runSimulation(sc, options);
  options.out_dir = b.string();
  options.threads = 2;
  sim::runSimulation(sc, options);
  for (const char* f : {"data.bag", "gt_labels.bag", "gt.tum", "gt_imu_bias.csv", "gt_cloud.pcd",
                        "pcd/000007.pcd"}) {
    INFO(f);
    CHECK(slurp(a / f) == slurp(b / f));
  }
  sim::Scenario other = sc;
  other.seed = 6;
  const fs::path c = fs::path(STLIO_TEST_DATA_DIR) / "sim_det_c";
  options.out_dir = c.string();
  sim::runSimulation(other, options);
  CHECK(slurp(a / "data.bag") != slurp(c / "data.bag"));
}
