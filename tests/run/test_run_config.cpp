// Sensor configs: every shipped file loads, is complete and matches the simulator's sensor
// models; unknown keys and bad values are errors that name the key path.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "stlio/run/run_config.hpp"
#include "stlio/sim/sensor_model.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using run::ConfigError;

namespace {

constexpr double kPi = 3.14159265358979323846;
fs::path sensorDir() { return fs::path(STLIO_SOURCE_DIR) / "config" / "sensors"; }
const char* const kSensors[] = {"vlp16", "hdl32e", "os1-64", "os1-128", "mid360", "avia"};

// Every key a complete sensor file carries (the extrinsic's rotation as rpy_deg).
std::set<std::string> allKeys() {
  return {"name",
          "description",
          "input.imu_topic",
          "input.points_topic",
          "input.time_convention",
          "input.stamp_position",
          "input.imu_accel_unit",
          "input.sweep_period",
          "input.rotation",
          "output.odom_frame",
          "output.child_frame",
          "extrinsic.translation",
          "extrinsic.rpy_deg",
          "preprocess.min_range",
          "preprocess.max_range",
          "preprocess.downsample_voxel",
          "lidar_noise.range_sigma",
          "lidar_noise.bearing_sigma_deg",
          "imu_noise.gyro_noise",
          "imu_noise.accel_noise",
          "imu_noise.gyro_bias_walk",
          "imu_noise.accel_bias_walk",
          "imu_init.window",
          "imu_init.max_gyro_std",
          "imu_init.max_accel_std",
          "registration.max_iterations",
          "registration.convergence_rotation",
          "registration.convergence_translation",
          "registration.min_matches",
          "map.voxel_size",
          "map.max_layer",
          "map.min_points_to_fit",
          "map.planarity_threshold",
          "map.max_points_per_plane",
          "map.max_voxels",
          "map.sigma_gate",
          "map.confirm_scans",
          "map.forget_after",
          "dynamic.consensus_share"};
}

std::set<std::string> keyPaths(const YAML::Node& node, const std::string& prefix = "") {
  std::set<std::string> out;
  for (const auto& kv : node) {
    const std::string path = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      const auto inner = keyPaths(kv.second, path + ".");
      out.insert(inner.begin(), inner.end());
    } else {
      out.insert(path);
    }
  }
  return out;
}

std::string errorOf(const std::string& yaml) {
  try {
    run::parseRunConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  FAIL("no ConfigError for:\n" << yaml);
  return {};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST_CASE("every shipped sensor config loads, is complete and matches the simulator") {
  const std::string readme = slurp(sensorDir() / "README.md");
  for (const char* name : kSensors) {
    INFO(name);
    const fs::path path = sensorDir() / (std::string(name) + ".yaml");
    const run::RunConfig c = run::loadRunConfig(path.string());
    CHECK(c.name == name);
    CHECK(keyPaths(YAML::LoadFile(path.string())) == allKeys());

    const sim::SensorSpec spec = sim::defaultSensorSpec(sim::parseSensorModel(name));
    CHECK(c.lio.body_T_lidar.translation().isApprox(spec.body_T_lidar.translation(), 1e-12));
    CHECK(c.lio.body_T_lidar.rotation().isApprox(spec.body_T_lidar.rotation(), 1e-12));
    CHECK(c.input.accel_unit ==
          (spec.imu_in_g ? AccelUnit::kStandardGravity : AccelUnit::kMetersPerSecondSquared));
    CHECK(c.lio.min_range >= spec.range_min);  // the simulator's returns start at range_min
    CHECK(c.lio.max_range <= spec.range_max);
    CHECK(c.input.imu_topic.empty());  // auto-detection: runs on any recording of the sensor
    CHECK(c.input.points_topic.empty());
    // NOTES.md ranges.
    CHECK(c.lio.downsample_voxel >= 0.3);
    CHECK(c.lio.downsample_voxel <= 0.5);
    CHECK(c.lio.map.voxel_size >= 0.5);
    CHECK(c.lio.map.voxel_size <= 2.0);
    CHECK(c.lio.range_sigma >= 0.02);
    CHECK(c.lio.range_sigma <= 0.04);
    CHECK(c.lio.bearing_sigma >= 0.05 * kPi / 180 - 1e-12);
    CHECK(c.lio.bearing_sigma <= 0.1 * kPi / 180 + 1e-12);
  }
  for (const std::string& key : allKeys()) {
    const std::string leaf = key.substr(key.find('.') + 1);
    INFO(key);
    CHECK(readme.find("`" + leaf + "`") != std::string::npos);
  }
  CHECK(readme.find("`quaternion`") != std::string::npos);
}

TEST_CASE("an empty config gives the documented defaults") {
  const run::RunConfig c = run::parseRunConfig("", "empty");
  const LioConfig d;
  CHECK(c.lio.min_range == d.min_range);
  CHECK(c.lio.downsample_voxel == d.downsample_voxel);
  CHECK(c.lio.bearing_sigma == Approx(d.bearing_sigma).epsilon(1e-12));
  CHECK(c.lio.map.voxel_size == d.map.voxel_size);
  CHECK(c.lio.body_T_lidar.isApprox(Eigen::Isometry3d::Identity()));
  CHECK(c.input.accel_unit == AccelUnit::kMetersPerSecondSquared);
  CHECK(c.input.decode.time == io::TimeConvention::kAuto);
  CHECK(c.input.decode.stamp == io::StampPosition::kSweepStart);
  CHECK(c.output.odom_frame == "odom");
  CHECK(c.output.child_frame == "base_link");
}

TEST_CASE("config values reach LioConfig in its units") {
  const run::RunConfig c = run::parseRunConfig(R"(
input: {time_convention: offset_time, stamp_position: end, imu_accel_unit: g}
extrinsic: {translation: [1, 2, 3], rpy_deg: [0, 0, 90]}
lidar_noise: {bearing_sigma_deg: 0.1}
map: {max_layer: 2, max_voxels: 5000, confirm_scans: 4, forget_after: 0}
)",
                                               "inline");
  CHECK(c.input.decode.time == io::TimeConvention::kOffsetTime);
  CHECK(c.input.decode.stamp == io::StampPosition::kSweepEnd);
  CHECK(c.input.accel_unit == AccelUnit::kStandardGravity);
  CHECK(c.lio.body_T_lidar.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // Yaw 90 deg: the LiDAR's x axis is the IMU's y axis.
  CHECK((c.lio.body_T_lidar.rotation() * Eigen::Vector3d::UnitX())
            .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  CHECK(c.lio.bearing_sigma == Approx(0.1 * kPi / 180));
  CHECK(c.lio.map.max_layer == 2);
  CHECK(c.lio.map.max_voxels == 5000);
  CHECK(c.lio.map.confirm_scans == 4);
  CHECK(c.lio.map.forget_after == 0);

  const run::RunConfig q = run::parseRunConfig(
      "extrinsic: {quaternion: [0, 0, 0.7071067811865476, 0.7071067811865476]}", "inline");
  CHECK(q.lio.body_T_lidar.rotation().isApprox(c.lio.body_T_lidar.rotation(), 1e-12));
}

TEST_CASE("health: and the input limits reach the config in its units; bad values name the key") {
  const run::RunConfig c = run::parseRunConfig(R"(
input: {max_cloud_points: 500000, max_stamp_jump: 2, max_clock_offset: 0.3,
        imu_accel_range_g: 8, imu_gyro_range_deg: 500}
health: {max_imu_gap: 0.05, max_scan_gap: 0.5, lost_after: 3, gap_rotation_rate_deg: 90,
         gap_acceleration: 0}
)",
                                               "inline");
  CHECK(c.input.limits.max_cloud_points == 500000);
  CHECK(c.input.limits.max_stamp_jump == 2);
  CHECK(c.input.limits.max_clock_offset == Approx(0.3));
  CHECK(c.input.limits.imu_accel_range == Approx(8 * 9.80665));
  CHECK(c.input.limits.imu_gyro_range == Approx(500 * kPi / 180));
  CHECK(c.lio.health.max_imu_gap == Approx(0.05));
  CHECK(c.lio.health.max_scan_gap == Approx(0.5));
  CHECK(c.lio.health.lost_after == 3);
  CHECK(c.lio.health.gap_rotation_rate == Approx(kPi / 2));
  CHECK(c.lio.health.gap_acceleration == 0);
  const run::RunConfig d = run::parseRunConfig("name: x", "inline");
  CHECK(d.lio.health.max_imu_gap == HealthConfig{}.max_imu_gap);
  CHECK(d.input.limits.max_cloud_points == run::InputLimits{}.max_cloud_points);

  CHECK_THAT(errorOf("health: {lost_after: 0}"), Catch::Contains("health.lost_after"));
  CHECK_THAT(errorOf("health: {gap_acceleration: -1}"), Catch::Contains("health.gap_acceleration"));
  CHECK_THAT(errorOf("health: {max_imu_gaps: 1}"), Catch::Contains("health.max_imu_gaps"));
  CHECK_THAT(errorOf("input: {max_cloud_points: 0}"), Catch::Contains("input.max_cloud_points"));
  CHECK_THAT(errorOf("input: {max_clock_offset: -1}"), Catch::Contains("input.max_clock_offset"));
  CHECK_THAT(errorOf("input: {imu_gyro_range_deg: 0}"),
             Catch::Contains("input.imu_gyro_range_deg"));
}

TEST_CASE("unknown keys are errors naming the key path") {
  CHECK_THAT(errorOf("map: {voxel_sise: 1.0}"), Catch::Contains("map.voxel_sise") &&
                                                    Catch::Contains("unknown key") &&
                                                    Catch::Contains("test.yaml"));
  CHECK_THAT(errorOf("mapp: {voxel_size: 1.0}"), Catch::Contains("mapp: unknown key"));
  CHECK_THAT(errorOf("input: {imu_topc: /imu}"), Catch::Contains("input.imu_topc"));
  CHECK_THAT(errorOf("extrinsic: {translation: [0, 0, 0], rpy: [0, 0, 0]}"),
             Catch::Contains("extrinsic.rpy"));
}

TEST_CASE("bad values are errors naming the key") {
  CHECK_THAT(errorOf("imu_noise: {gyro_noise: -1.0e-3}"),
             Catch::Contains("imu_noise.gyro_noise") && Catch::Contains("> 0"));
  CHECK_THAT(errorOf("lidar_noise: {range_sigma: 0}"), Catch::Contains("lidar_noise.range_sigma"));
  CHECK_THAT(errorOf("preprocess: {min_range: 5, max_range: 2}"),
             Catch::Contains("preprocess.min_range"));
  CHECK_THAT(errorOf("preprocess: {downsample_voxel: abc}"),
             Catch::Contains("preprocess.downsample_voxel") && Catch::Contains("abc"));
  CHECK_THAT(errorOf("registration: {max_iterations: 0}"),
             Catch::Contains("registration.max_iterations"));
  CHECK_THAT(errorOf("registration: {max_iterations: 2.5}"),
             Catch::Contains("registration.max_iterations"));
  CHECK_THAT(errorOf("map: {max_voxels: -3}"), Catch::Contains("map.max_voxels"));
  CHECK_THAT(errorOf("map: {confirm_scans: 0}"), Catch::Contains("map.confirm_scans"));
  CHECK_THAT(errorOf("map: {forget_after: -1}"), Catch::Contains("map.forget_after"));
  CHECK_THAT(errorOf("input: {time_convention: stamp}"),
             Catch::Contains("input.time_convention") && Catch::Contains("stamp"));
  CHECK_THAT(errorOf("input: {stamp_position: middle}"), Catch::Contains("input.stamp_position"));
  CHECK_THAT(errorOf("input: {imu_accel_unit: ft/s^2}"), Catch::Contains("input.imu_accel_unit"));
  CHECK_THAT(errorOf("extrinsic: {translation: [0, 0]}"),
             Catch::Contains("extrinsic.translation") && Catch::Contains("3 numbers"));
  CHECK_THAT(errorOf("extrinsic: {rpy_deg: [0, 0, 0], quaternion: [0, 0, 0, 1]}"),
             Catch::Contains("not both"));
  CHECK_THAT(errorOf("extrinsic: {quaternion: [0, 0, 0, 2]}"),
             Catch::Contains("extrinsic.quaternion") && Catch::Contains("unit length"));
  CHECK_THAT(errorOf("input: [1, 2]"), Catch::Contains("input: expected a map"));
  CHECK_THAT(errorOf("map: {voxel_size: [1"), Catch::Contains("not valid YAML"));
}

TEST_CASE("dynamic: keys reach the config, bad values are errors naming the key") {
  const run::RunConfig c = run::parseRunConfig(
      "dynamic: {mode: sequential, grid_cells: [0.4, 1.6], threshold: 0.2, consensus_cell: 0,\n"
      "          window_seconds: 2.0, register_unreliable: false, neighbourhood: nearest}",
      "test");
  CHECK(c.lio.dynamic.mode == DynamicMode::kSequential);
  CHECK(c.lio.dynamic.grid_cells == std::vector<double>{0.4, 1.6});
  CHECK(c.lio.dynamic.stability.threshold == 0.2);
  CHECK(c.lio.dynamic.stability.consensus_cell == 0);
  CHECK(c.lio.dynamic.window.window_seconds == 2.0);
  CHECK_FALSE(c.lio.dynamic.register_unreliable);
  CHECK(c.lio.dynamic.neighbourhood == Neighbourhood::kNearest);
  CHECK(run::parseRunConfig("dynamic: {mode: off}", "test").lio.dynamic.mode == DynamicMode::kOff);
  const StabilityConfig own =
      run::parseRunConfig(
          "dynamic: {surface_tolerance: 0.1, surface_min_points: 8, surface_max_flatness: 0.2}",
          "test")
          .lio.dynamic.stability;
  CHECK(own.surface_tolerance == 0.1);
  CHECK(own.surface_min_points == 8);
  CHECK(own.surface_max_flatness == 0.2);
  CHECK_THAT(errorOf("dynamic: {surface_tolerance: -0.1}"),
             Catch::Contains("dynamic.surface_tolerance"));
  CHECK_THAT(errorOf("dynamic: {surface_min_points: 2}"),
             Catch::Contains("dynamic.surface_min_points"));
  CHECK_THAT(errorOf("dynamic: {surface_max_flatness: 1.5}"),
             Catch::Contains("dynamic.surface_max_flatness"));
  CHECK(run::parseRunConfig("", "test").lio.dynamic.mode == DynamicMode::kJoint);

  CHECK_THAT(errorOf("dynamic: {mode: fast}"),
             Catch::Contains("dynamic.mode") && Catch::Contains("off, sequential or joint"));
  CHECK_THAT(errorOf("dynamic: {grid_cells: [1.0, 0.5]}"), Catch::Contains("dynamic.grid_cells"));
  CHECK_THAT(errorOf("dynamic: {grid_cells: [0.001]}"), Catch::Contains("dynamic.grid_cells"));
  CHECK_THAT(errorOf("dynamic: {grid_cells: [0.5, 1, 2, 4, 8]}"),
             Catch::Contains("dynamic.grid_cells"));
  CHECK_THAT(errorOf("dynamic: {threshold: 1.0}"), Catch::Contains("dynamic.threshold"));
  CHECK_THAT(errorOf("dynamic: {window_seconds: 30}"), Catch::Contains("dynamic.window_seconds"));
  CHECK_THAT(errorOf("dynamic: {min_frames: 65}"), Catch::Contains("dynamic.min_frames"));
  CHECK_THAT(errorOf("dynamic: {search_radius: 0.001}"), Catch::Contains("dynamic.search_radius"));
  CHECK_THAT(errorOf("dynamic: {consensus_cell: 50}"), Catch::Contains("dynamic.consensus_cell"));
  CHECK_THAT(errorOf("dynamic: {consensus_share: 1.5}"),
             Catch::Contains("dynamic.consensus_share"));
  CHECK_THAT(errorOf("dynamic: {neighbourhood: nearest, neighbours: 5, min_neighbours: 10}"),
             Catch::Contains("dynamic.min_neighbours"));
  CHECK_THAT(errorOf("dynamic: {windows_seconds: 1}"), Catch::Contains("dynamic.windows_seconds"));
}

TEST_CASE("consistency: and static_map: keys reach the config, bad values are errors") {
  const run::RunConfig c = run::parseRunConfig(
      "consistency: {enabled: false, eps: 0.8, min_neighbours: 4, max_box_volume: 50,\n"
      "              grow_distance: 0.5, voxel_size: 0.3, lifetime_seconds: 3, min_scans: 4}\n"
      "static_map: {resolution: 0.02, removal_voxel: 0.08, max_points: 1000, full_after: 8}",
      "test");
  const SpatialConsistencyConfig& k = c.lio.mapping.consistency;
  CHECK_FALSE(k.enabled);
  CHECK(k.cluster.eps == 0.8);
  CHECK(k.cluster.min_points == 4);
  CHECK(k.max_box_volume == 50);
  CHECK(k.grow_distance == 0.5);
  CHECK(k.short_term.voxel_size == 0.3);
  CHECK(k.short_term.lifetime_seconds == 3);
  CHECK(k.short_term.min_scans == 4);
  CHECK(c.lio.mapping.map.resolution == 0.02);
  CHECK(c.lio.mapping.map.removal_voxel == 0.08);
  CHECK(c.lio.mapping.map.max_points == 1000);
  CHECK(c.lio.mapping.map.full_after == 8);
  CHECK(run::parseRunConfig("consistency: {grow_distance: auto}", "test")
            .lio.mapping.consistency.grow_distance < 0);
  CHECK(run::parseRunConfig("", "test").lio.mapping.consistency.grow_distance < 0);  // auto

  const LongTermSurfaceConfig lt =
      run::parseRunConfig(
          "consistency: {long_term_min_scans: 4, long_term_max_sigma: 1.5,\n"
          "              long_term_max_tilt_deg: 10, long_term_min_depth: 0.5}",
          "test")
          .lio.mapping.consistency.long_term;
  CHECK(lt.min_scans == 4);
  CHECK(lt.max_sigma == 1.5);
  CHECK(lt.max_tilt == Approx(10 * 3.14159265358979 / 180));
  CHECK(lt.min_depth == 0.5);
  CHECK(run::parseRunConfig("", "test").lio.mapping.consistency.long_term.min_scans == 2);
  CHECK_THAT(errorOf("consistency: {long_term_max_tilt_deg: 120}"),
             Catch::Contains("consistency.long_term_max_tilt_deg"));
  CHECK_THAT(errorOf("consistency: {long_term_min_scans: -1}"),
             Catch::Contains("consistency.long_term_min_scans"));
  CHECK_THAT(errorOf("consistency: {grow_distance: far}"),
             Catch::Contains("consistency.grow_distance"));
  CHECK_THAT(errorOf("consistency: {static_overlap: 1.5}"),
             Catch::Contains("consistency.static_overlap"));
  CHECK_THAT(errorOf("consistency: {min_scans: 65}"), Catch::Contains("consistency.min_scans"));
  CHECK_THAT(errorOf("consistency: {voxel_size: 0.05, max_range: 2000}"),
             Catch::Contains("consistency.max_range") && Catch::Contains("32765"));
  CHECK(run::parseRunConfig("consistency: {voxel_size: 0.2, max_range: 6553}", "test")
            .lio.mapping.consistency.short_term.max_range == 6553);
  CHECK_THAT(errorOf("consistency: {max_elongation: 0.5}"),
             Catch::Contains("consistency.max_elongation"));
  CHECK_THAT(errorOf("consistency: {epsilon: 1}"), Catch::Contains("consistency.epsilon"));
  CHECK_THAT(errorOf("static_map: {resolution: 0.1}"), Catch::Contains("static_map.resolution"));
  CHECK_THAT(errorOf("static_map: {removal_voxel: 0.17}"),
             Catch::Contains("static_map.removal_voxel"));
  CHECK_THAT(errorOf("static_map: {max_points: 0}"), Catch::Contains("static_map.max_points"));
  CHECK_THAT(errorOf("static_map: {full_after: -2}"), Catch::Contains("static_map.full_after"));
  CHECK_THAT(errorOf("preprocess: {downsample_voxel: 0.5}\nconsistency: {eps: 0.3}"),
             Catch::Contains("consistency.eps") && Catch::Contains("downsample_voxel"));
}

TEST_CASE("a missing config file is a ConfigError naming it") {
  CHECK_THROWS_WITH(run::loadRunConfig("/nonexistent/sensor.yaml"),
                    Catch::Contains("/nonexistent/sensor.yaml"));
}

TEST_CASE("registration.vehicle_prior: off by default, its keys reach the config") {
  const VehiclePriorConfig off = run::parseRunConfig("", "test").lio.vehicle;
  CHECK_FALSE(off.enabled);
  const VehiclePriorConfig v =
      run::parseRunConfig(
          "registration:\n"
          "  vehicle_prior:\n"
          "    enabled: true\n"
          "    velocity_sigma: 0.02\n"
          "    reference: {translation: [-1.2, 0, -0.5], rpy_deg: [0, 0, 90]}\n",
          "test")
          .lio.vehicle;
  CHECK(v.enabled);
  CHECK(v.velocity_sigma == 0.02);
  CHECK((v.reference_in_body - Eigen::Vector3d(-1.2, 0, -0.5)).norm() < 1e-12);
  // The vehicle's x axis is the body's y: a body vector along y is forward in the vehicle.
  CHECK((v.vehicle_R_body * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm() < 1e-12);
  CHECK_THAT(errorOf("registration: {vehicle_prior: {velocity_sigma: 0}}"),
             Catch::Contains("registration.vehicle_prior.velocity_sigma"));
  CHECK_THAT(
      errorOf("registration: {vehicle_prior: {enable: true}}"),
      Catch::Contains("registration.vehicle_prior.enable") && Catch::Contains("unknown key"));
  CHECK_THAT(errorOf("registration: {vehicle_prior: {reference: {quaternion: [0, 0, 0, 2]}}}"),
             Catch::Contains("registration.vehicle_prior.reference.quaternion"));
}

TEST_CASE("config/platforms: every fragment is a config by itself; vehicle.yaml sets the prior") {
  const fs::path dir = fs::path(STLIO_SOURCE_DIR) / "config" / "platforms";
  int fragments = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path());
    CHECK_NOTHROW(run::loadRunConfig(e.path().string()));
    ++fragments;
  }
  CHECK(fragments >= 1);
  const run::RunConfig vehicle = run::loadRunConfig((dir / "vehicle.yaml").string());
  CHECK(vehicle.lio.vehicle.enabled);
  CHECK(vehicle.lio.dynamic.stability.surface_tolerance > 0);
}
