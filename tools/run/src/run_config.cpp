// Sensor YAML -> RunConfig. Absent keys keep the defaults of LioConfig / InputConfig /
// OutputConfig, so a config file only needs what differs; every key is documented in
// config/sensors/README.md.
#include "stlio/run/run_config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "extrinsic_parse.hpp"
#include "stlio/yaml/strict_map.hpp"

namespace stlio::run {
namespace {

using yaml::StrictMap;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void readInput(StrictMap m, InputConfig& in) {
  in.imu_topic = m.text("imu_topic", in.imu_topic);
  in.points_topic = m.text("points_topic", in.points_topic);

  const std::string convention = m.text("time_convention", "auto");
  try {
    in.decode.time = io::parseTimeConvention(convention);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(m.where("time_convention") + ": " + e.what());
  }
  const std::string stamp = m.text("stamp_position", "start");
  if (stamp == "start") {
    in.decode.stamp = io::StampPosition::kSweepStart;
  } else if (stamp == "end") {
    in.decode.stamp = io::StampPosition::kSweepEnd;
  } else {
    throw ConfigError(m.where("stamp_position") + ": '" + stamp + "' is not start or end");
  }
  const std::string unit = m.text("imu_accel_unit", "m/s^2");
  if (unit == "m/s^2") {
    in.accel_unit = AccelUnit::kMetersPerSecondSquared;
  } else if (unit == "g") {
    in.accel_unit = AccelUnit::kStandardGravity;
  } else {
    throw ConfigError(m.where("imu_accel_unit") + ": '" + unit + "' is not m/s^2 or g");
  }
  in.decode.sweep_period = m.positive("sweep_period", in.decode.sweep_period);
  const std::string rotation = m.text("rotation", "clockwise");
  if (rotation != "clockwise" && rotation != "counterclockwise")
    throw ConfigError(m.where("rotation") + ": '" + rotation +
                      "' is not clockwise or counterclockwise");
  in.decode.clockwise = rotation == "clockwise";
  InputLimits& l = in.limits;
  l.max_cloud_points = static_cast<uint32_t>(
      m.integer("max_cloud_points", static_cast<int>(l.max_cloud_points), 1, 100'000'000));
  l.max_stamp_jump = m.positive("max_stamp_jump", l.max_stamp_jump);
  l.max_clock_offset = m.positive("max_clock_offset", l.max_clock_offset);
  l.imu_accel_range =
      m.positive("imu_accel_range_g", l.imu_accel_range / kStandardGravity) * kStandardGravity;
  l.imu_gyro_range = m.positive("imu_gyro_range_deg", l.imu_gyro_range / kDegToRad) * kDegToRad;
  m.finish();
}

void readOutput(StrictMap m, OutputConfig& out) {
  out.odom_frame = m.text("odom_frame", out.odom_frame);
  out.child_frame = m.text("child_frame", out.child_frame);
  if (out.odom_frame.empty()) throw ConfigError(m.where("odom_frame") + ": must not be empty");
  if (out.child_frame.empty()) throw ConfigError(m.where("child_frame") + ": must not be empty");
  m.finish();
}

void readPreprocess(StrictMap m, LioConfig& c) {
  c.min_range = m.nonNegative("min_range", c.min_range);
  c.max_range = m.positive("max_range", c.max_range);
  if (!(c.min_range < c.max_range))
    throw ConfigError(m.where("min_range") + ": must be below max_range (" +
                      std::to_string(c.min_range) + " >= " + std::to_string(c.max_range) + ")");
  c.downsample_voxel = m.positive("downsample_voxel", c.downsample_voxel);
  m.finish();
}

void readLidarNoise(StrictMap m, LioConfig& c) {
  c.range_sigma = m.positive("range_sigma", c.range_sigma);
  c.bearing_sigma = m.positive("bearing_sigma_deg", c.bearing_sigma / kDegToRad) * kDegToRad;
  m.finish();
}

void readImuNoise(StrictMap m, LioConfig& c) {
  c.gyro_noise = m.positive("gyro_noise", c.gyro_noise);
  c.accel_noise = m.positive("accel_noise", c.accel_noise);
  c.gyro_bias_walk = m.positive("gyro_bias_walk", c.gyro_bias_walk);
  c.accel_bias_walk = m.positive("accel_bias_walk", c.accel_bias_walk);
  m.finish();
}

void readImuInit(StrictMap m, ImuInitOptions& o) {
  o.window = m.positive("window", o.window);
  o.max_gyro_std = m.positive("max_gyro_std", o.max_gyro_std);
  o.max_accel_std = m.positive("max_accel_std", o.max_accel_std);
  m.finish();
}

void readRegistration(StrictMap m, LioConfig& c) {
  c.max_iterations = m.integer("max_iterations", c.max_iterations, 1, 100);
  c.convergence_rotation = m.positive("convergence_rotation", c.convergence_rotation);
  c.convergence_translation = m.positive("convergence_translation", c.convergence_translation);
  c.min_matches = m.integer("min_matches", c.min_matches, 1, 1000000);
  StrictMap v = m.child("vehicle_prior");
  VehiclePriorConfig& p = c.vehicle;
  p.enabled = v.get<bool>("enabled", p.enabled);
  p.velocity_sigma = v.positive("velocity_sigma", p.velocity_sigma);
  // The reference point (rear axle centre) and the vehicle's axes in the body frame, written as
  // an extrinsic is.
  const Eigen::Isometry3d body_T_vehicle = readExtrinsic(v.child("reference"));
  p.vehicle_R_body = body_T_vehicle.linear().transpose();
  p.reference_in_body = body_T_vehicle.translation();
  v.finish();
  m.finish();
}

void readHealth(StrictMap m, HealthConfig& c) {
  c.max_imu_gap = m.positive("max_imu_gap", c.max_imu_gap);
  c.max_scan_gap = m.positive("max_scan_gap", c.max_scan_gap);
  c.lost_after = m.positive("lost_after", c.lost_after);
  c.gap_rotation_rate =
      m.nonNegative("gap_rotation_rate_deg", c.gap_rotation_rate / kDegToRad) * kDegToRad;
  c.gap_acceleration = m.nonNegative("gap_acceleration", c.gap_acceleration);
  m.finish();
}

// A size or cap: an integer >= 1, wider than StrictMap::integer's int.
size_t count(StrictMap& m, const std::string& key, size_t fallback) {
  const long long v = m.get<long long>(key, static_cast<long long>(fallback));
  if (v < 1)
    throw ConfigError(m.where(key) + ": must be an integer >= 1 (got " + std::to_string(v) + ")");
  return static_cast<size_t>(v);
}

void readMap(StrictMap m, VoxelMapConfig& c) {
  c.voxel_size = m.positive("voxel_size", c.voxel_size);
  c.max_layer = m.integer("max_layer", c.max_layer, 0, 8);
  c.min_points_to_fit = m.integer("min_points_to_fit", c.min_points_to_fit, 3, 100000);
  c.planarity_threshold = m.positive("planarity_threshold", c.planarity_threshold);
  c.max_points_per_plane =
      m.integer("max_points_per_plane", c.max_points_per_plane, c.min_points_to_fit, 100000000);
  c.max_voxels = count(m, "max_voxels", c.max_voxels);
  c.sigma_gate = m.positive("sigma_gate", c.sigma_gate);
  c.confirm_scans = m.integer("confirm_scans", c.confirm_scans, 1, 1000);
  c.forget_after = static_cast<uint32_t>(
      m.integer("forget_after", static_cast<int>(c.forget_after), 0, 1000000));
  m.finish();
}

// Grid cells and search radii: smaller ones make neighbourhoods empty or searches huge.
constexpr double kMinCell = 0.05, kMaxCell = 20.0;  // m

double cellSize(StrictMap& m, const std::string& key, double fallback) {
  const double v = m.positive(key, fallback);
  if (!(v >= kMinCell && v <= kMaxCell))
    throw ConfigError(m.where(key) + ": must be in [" + std::to_string(kMinCell) + ", " +
                      std::to_string(kMaxCell) + "] m, got " + std::to_string(v));
  return v;
}

void readDynamic(StrictMap m, DynamicConfig& c) {
  c.mode = parseDynamicMode(m.text("mode", toString(c.mode)), m.where("mode"));
  c.classify_iterations = m.integer("classify_iterations", c.classify_iterations, 0, 100);
  c.register_unreliable = m.get<bool>("register_unreliable", c.register_unreliable);
  c.map_unreliable = m.get<bool>("map_unreliable", c.map_unreliable);
  const std::string nb = m.text("neighbourhood", toString(c.neighbourhood));
  if (nb == "cells") {
    c.neighbourhood = Neighbourhood::kCells;
  } else if (nb == "nearest") {
    c.neighbourhood = Neighbourhood::kNearest;
  } else {
    throw ConfigError(m.where("neighbourhood") + ": '" + nb + "' is not cells or nearest");
  }
  if (m.has("grid_cells")) {
    const YAML::Node cells = m.raw("grid_cells");
    if (!cells.IsNull()) {
      if (!cells.IsSequence() || cells.size() < 1 || cells.size() > StabilityClassifier::kMaxLevels)
        throw ConfigError(m.where("grid_cells") + ": expected a list of 1 to 4 cell sizes (m)");
      c.grid_cells.clear();
      for (size_t i = 0; i < cells.size(); ++i) {
        double v = 0;
        try {
          v = cells[i].as<double>();
        } catch (const YAML::Exception&) {
          v = -1;
        }
        if (!(v >= kMinCell && v <= kMaxCell) ||
            (!c.grid_cells.empty() && !(v > c.grid_cells.back())))
          throw ConfigError(m.where("grid_cells") + ": cell sizes must increase, each in [" +
                            std::to_string(kMinCell) + ", " + std::to_string(kMaxCell) +
                            "] m, got " + YAML::Dump(cells[i]));
        c.grid_cells.push_back(v);
      }
    }
  }
  c.window.window_seconds = m.positive("window_seconds", c.window.window_seconds);
  // Shorter windows cannot show slow motion; longer ones outgrow the 64 frames a cell tells
  // apart at 10 Hz and re-reference the cell moments every frame.
  if (c.window.window_seconds < 0.3 || c.window.window_seconds > 6.0)
    throw ConfigError(m.where("window_seconds") + ": must be in [0.3, 6] s, got " +
                      std::to_string(c.window.window_seconds));
  c.window.max_points = static_cast<size_t>(
      m.integer("window_max_points", static_cast<int>(c.window.max_points), 1000, 100000000));
  StabilityConfig& s = c.stability;
  s.threshold = m.positive("threshold", s.threshold);
  if (!(s.threshold < 1.0))
    throw ConfigError(m.where("threshold") +
                      ": |d| is at most 1, so the threshold must be below 1");
  s.neighbours = m.integer("neighbours", s.neighbours, 3, 1000);
  s.search_radius = cellSize(m, "search_radius", s.search_radius);
  s.normal.max_distance = cellSize(m, "max_distance", s.normal.max_distance);
  s.refetch_distance = m.nonNegative("refetch_distance", s.refetch_distance);
  s.reuse_distance = m.nonNegative("reuse_distance", s.reuse_distance);
  s.normal.time_scale = m.positive("time_scale", s.normal.time_scale);
  s.normal.min_neighbours = m.integer("min_neighbours", s.normal.min_neighbours, 3, 1000);
  // Cells tell at most 64 frames apart.
  s.normal.min_frames = m.integer("min_frames", s.normal.min_frames, 1, 64);
  s.coarse_min_frames = m.integer("coarse_min_frames", s.coarse_min_frames, 1, 64);
  s.coarse_max_fine_frames = m.integer("coarse_max_fine_frames", s.coarse_max_fine_frames, 0, 1000);
  s.consensus_cell = m.nonNegative("consensus_cell", s.consensus_cell);
  if (s.consensus_cell != 0 && !(s.consensus_cell >= kMinCell && s.consensus_cell <= 5.0))
    throw ConfigError(m.where("consensus_cell") + ": must be 0 (off) or in [" +
                      std::to_string(kMinCell) + ", 5] m");
  s.consensus_share = m.positive("consensus_share", s.consensus_share);
  if (s.consensus_share > 1.0)
    throw ConfigError(m.where("consensus_share") + ": a share, at most 1");
  s.consensus_min_points = m.integer("consensus_min_points", s.consensus_min_points, 1, 100000);
  s.recent_seconds = m.nonNegative("recent_seconds", s.recent_seconds);
  s.surface_tolerance = m.nonNegative("surface_tolerance", s.surface_tolerance);
  s.surface_min_points = m.integer("surface_min_points", s.surface_min_points, 3, 100000);
  s.surface_max_flatness = m.positive("surface_max_flatness", s.surface_max_flatness);
  if (s.surface_max_flatness > 1.0)
    throw ConfigError(m.where("surface_max_flatness") + ": an eigenvalue ratio, at most 1");
  s.normal.min_time_std = m.positive("min_time_std", s.normal.min_time_std);
  s.normal.max_time_residual_share =
      m.positive("max_time_residual_share", s.normal.max_time_residual_share);
  if (c.neighbourhood == Neighbourhood::kNearest && s.normal.min_neighbours > s.neighbours)
    throw ConfigError(m.where("min_neighbours") + ": must not exceed neighbours (" +
                      std::to_string(s.normal.min_neighbours) + " > " +
                      std::to_string(s.neighbours) + ")");
  // The window's hash grid is sized for the first, cheap search.
  c.window.cell_size = std::min(s.search_radius, s.normal.max_distance);
  m.finish();
}

// Bounds checked here for clear errors; the classes check them again.
void readConsistency(StrictMap m, SpatialConsistencyConfig& c) {
  c.enabled = m.get<bool>("enabled", c.enabled);
  c.cluster.eps = m.positive("eps", c.cluster.eps);
  c.cluster.min_points = m.integer("min_neighbours", c.cluster.min_points, 1, 1000);
  c.min_cluster_points = m.integer("min_cluster_points", c.min_cluster_points, 1, 100000000);
  c.max_cluster_points =
      m.integer("max_cluster_points", c.max_cluster_points, c.min_cluster_points, 100000000);
  c.max_box_volume = m.positive("max_box_volume", c.max_box_volume);
  c.max_elongation = m.positive("max_elongation", c.max_elongation);
  if (c.max_elongation < 1.0)
    throw ConfigError(m.where("max_elongation") + ": a ratio of box edges, at least 1");
  c.static_overlap = m.positive("static_overlap", c.static_overlap);
  if (c.static_overlap > 1.0) throw ConfigError(m.where("static_overlap") + ": a share, at most 1");
  if (m.has("grow_distance")) {
    const YAML::Node g = m.raw("grow_distance");
    if (g.IsScalar() && g.Scalar() == "auto") {
      c.grow_distance = -1.0;  // twice the downsampling voxel
    } else {
      c.grow_distance = m.nonNegative("grow_distance", 0.0);
      if (c.grow_distance > 5.0)
        throw ConfigError(m.where("grow_distance") + ": auto, 0 (off) or at most 5 m");
    }
  }
  c.long_term.min_scans = m.integer("long_term_min_scans", c.long_term.min_scans, 0, 1000000);
  c.long_term.max_sigma = m.positive("long_term_max_sigma", c.long_term.max_sigma);
  const double tilt_deg = m.positive("long_term_max_tilt_deg", c.long_term.max_tilt / kDegToRad);
  if (tilt_deg > 90.0)
    throw ConfigError(m.where("long_term_max_tilt_deg") +
                      ": an angle from the vertical, at most 90");
  c.long_term.max_tilt = tilt_deg * kDegToRad;
  c.long_term.min_depth = m.nonNegative("long_term_min_depth", c.long_term.min_depth);
  ShortTermStaticMapConfig& t = c.short_term;
  t.voxel_size = cellSize(m, "voxel_size", t.voxel_size);
  t.lifetime_seconds = m.positive("lifetime_seconds", t.lifetime_seconds);
  t.min_points = m.integer("min_points", t.min_points, 1, 100000);
  t.min_scans = m.integer("min_scans", t.min_scans, 1, 64);  // a 64-bit mask of scans
  t.max_range = m.positive("max_range", t.max_range);
  if (t.max_range / t.voxel_size > ShortTermStaticMapConfig::kMaxRangeVoxels)
    throw ConfigError(m.where("max_range") + ": must be at most " +
                      std::to_string(static_cast<int>(ShortTermStaticMapConfig::kMaxRangeVoxels)) +
                      " voxel_size");
  t.max_voxels = count(m, "max_voxels", t.max_voxels);
  m.finish();
}

void readStaticMap(StrictMap m, StaticMapConfig& c) {
  c.resolution = m.positive("resolution", c.resolution);
  if (c.resolution > 0.05 || c.resolution < 0.005)
    throw ConfigError(m.where("resolution") +
                      ": must be in [0.005, 0.05] m (the map stays at point level)");
  c.removal_voxel = m.positive("removal_voxel", c.removal_voxel);
  const double ratio = c.removal_voxel / c.resolution;
  if (std::abs(ratio - std::round(ratio)) > 1e-6 || ratio < 0.5 || ratio > 4.5)
    throw ConfigError(m.where("removal_voxel") + ": must be 1, 2, 3 or 4 times resolution (got " +
                      std::to_string(c.removal_voxel) + " m)");
  c.min_spacing = m.nonNegative("min_spacing", c.min_spacing);
  if (!(c.min_spacing >= 0) || c.min_spacing > c.removal_voxel)
    throw ConfigError(m.where("min_spacing") + ": must be at most removal_voxel (got " +
                      std::to_string(c.min_spacing) + ")");
  c.full_after =
      static_cast<uint32_t>(m.integer("full_after", static_cast<int>(c.full_after), 0, 255));
  c.max_points = count(m, "max_points", c.max_points);
  m.finish();
}

}  // namespace

DynamicMode parseDynamicMode(const std::string& text, const std::string& where) {
  for (DynamicMode d : {DynamicMode::kOff, DynamicMode::kSequential, DynamicMode::kJoint})
    if (text == toString(d)) return d;
  throw ConfigError(where + ": '" + text + "' is not off, sequential or joint");
}

const char* accelUnitName(AccelUnit unit) {
  return unit == AccelUnit::kStandardGravity ? "g" : "m/s^2";
}

RunConfig parseRunConfig(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": not valid YAML: " + e.what());
  }
  RunConfig config;
  try {
    StrictMap top(root, "");
    config.name = top.text("name", "");
    config.description = top.text("description", "");
    readInput(top.child("input"), config.input);
    readOutput(top.child("output"), config.output);
    config.lio.body_T_lidar = readExtrinsic(top.child("extrinsic"));
    readPreprocess(top.child("preprocess"), config.lio);
    readLidarNoise(top.child("lidar_noise"), config.lio);
    readImuNoise(top.child("imu_noise"), config.lio);
    readImuInit(top.child("imu_init"), config.lio.init);
    readRegistration(top.child("registration"), config.lio);
    readHealth(top.child("health"), config.lio.health);
    readMap(top.child("map"), config.lio.map);
    readDynamic(top.child("dynamic"), config.lio.dynamic);
    readConsistency(top.child("consistency"), config.lio.mapping.consistency);
    readStaticMap(top.child("static_map"), config.lio.mapping.map);
    // DBSCAN runs on the downsampled points, one per voxel: a smaller eps links none of them.
    const double eps = config.lio.mapping.consistency.cluster.eps;
    if (eps < config.lio.downsample_voxel)
      throw ConfigError("consistency.eps: " + std::to_string(eps) +
                        " m is below preprocess.downsample_voxel (" +
                        std::to_string(config.lio.downsample_voxel) +
                        " m): the downsampled unstable points would all be isolated");
    top.finish();
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  return config;
}

std::string readConfigFile(const std::string& path, const std::string& what) {
  constexpr std::uintmax_t kMaxBytes = 1 << 20;
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status))
    throw ConfigError("cannot read the " + what + " '" + path + "': no such file");
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError("the " + what + " '" + path + "' is not a regular file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  if (!error && bytes > kMaxBytes)
    throw ConfigError("the " + what + " '" + path + "' is " + std::to_string(bytes) +
                      " bytes: more than any config (1 MB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read the " + what + " '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

RunConfig loadRunConfig(const std::string& path) {
  return parseRunConfig(readConfigFile(path, "sensor config"), path);
}

}  // namespace stlio::run
