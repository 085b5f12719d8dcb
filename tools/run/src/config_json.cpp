#include "config_json.hpp"

#include <Eigen/Geometry>

namespace stlio::run {

nlohmann::ordered_json configJson(const RunConfig& c) {
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  using json = nlohmann::ordered_json;
  const LioConfig& l = c.lio;
  const Eigen::Quaterniond q(l.body_T_lidar.rotation());
  const Eigen::Vector3d t = l.body_T_lidar.translation();
  json j;
  j["name"] = c.name;
  j["input"] = {
      {"imu_topic", c.input.imu_topic},
      {"points_topic", c.input.points_topic},
      {"time_convention", io::toString(c.input.decode.time)},
      {"stamp_position", c.input.decode.stamp == io::StampPosition::kSweepEnd ? "end" : "start"},
      {"imu_accel_unit", accelUnitName(c.input.accel_unit)},
      {"sweep_period", c.input.decode.sweep_period},
      {"rotation", c.input.decode.clockwise ? "clockwise" : "counterclockwise"},
      {"max_cloud_points", c.input.limits.max_cloud_points},
      {"max_stamp_jump", c.input.limits.max_stamp_jump},
      {"max_clock_offset", c.input.limits.max_clock_offset},
      {"imu_accel_range_g", c.input.limits.imu_accel_range / kStandardGravity},
      {"imu_gyro_range_deg", c.input.limits.imu_gyro_range * kRadToDeg}};
  j["output"] = {{"odom_frame", c.output.odom_frame}, {"child_frame", c.output.child_frame}};
  j["extrinsic"] = {{"translation", {t.x(), t.y(), t.z()}},
                    {"quaternion", {q.x(), q.y(), q.z(), q.w()}}};
  j["preprocess"] = {{"min_range", l.min_range},
                     {"max_range", l.max_range},
                     {"downsample_voxel", l.downsample_voxel}};
  j["lidar_noise"] = {{"range_sigma", l.range_sigma},
                      {"bearing_sigma_deg", l.bearing_sigma * kRadToDeg}};
  j["imu_noise"] = {{"gyro_noise", l.gyro_noise},
                    {"accel_noise", l.accel_noise},
                    {"gyro_bias_walk", l.gyro_bias_walk},
                    {"accel_bias_walk", l.accel_bias_walk}};
  j["imu_init"] = {{"window", l.init.window},
                   {"max_gyro_std", l.init.max_gyro_std},
                   {"max_accel_std", l.init.max_accel_std}};
  j["registration"] = {{"max_iterations", l.max_iterations},
                       {"convergence_rotation", l.convergence_rotation},
                       {"convergence_translation", l.convergence_translation},
                       {"min_matches", l.min_matches}};
  {
    const VehiclePriorConfig& v = l.vehicle;
    const Eigen::Quaterniond q(v.vehicle_R_body.transpose());  // body_R_vehicle
    const Eigen::Vector3d& t = v.reference_in_body;
    j["registration"]["vehicle_prior"] = {
        {"enabled", v.enabled},
        {"velocity_sigma", v.velocity_sigma},
        {"reference",
         {{"translation", {t.x(), t.y(), t.z()}}, {"quaternion", {q.x(), q.y(), q.z(), q.w()}}}}};
  }
  j["health"] = {{"max_imu_gap", l.health.max_imu_gap},
                 {"max_scan_gap", l.health.max_scan_gap},
                 {"lost_after", l.health.lost_after},
                 {"gap_rotation_rate_deg", l.health.gap_rotation_rate * kRadToDeg},
                 {"gap_acceleration", l.health.gap_acceleration}};
  j["map"] = {{"voxel_size", l.map.voxel_size},
              {"max_layer", l.map.max_layer},
              {"min_points_to_fit", l.map.min_points_to_fit},
              {"planarity_threshold", l.map.planarity_threshold},
              {"max_points_per_plane", l.map.max_points_per_plane},
              {"max_voxels", l.map.max_voxels},
              {"sigma_gate", l.map.sigma_gate},
              {"confirm_scans", l.map.confirm_scans},
              {"forget_after", l.map.forget_after}};
  const DynamicConfig& d = l.dynamic;
  const StabilityConfig& s = d.stability;
  j["dynamic"] = {{"mode", toString(d.mode)},
                  {"classify_iterations", d.classify_iterations},
                  {"neighbourhood", toString(d.neighbourhood)},
                  {"grid_cells", d.grid_cells},
                  {"coarse_min_frames", s.coarse_min_frames},
                  {"coarse_max_fine_frames", s.coarse_max_fine_frames},
                  {"consensus_cell", s.consensus_cell},
                  {"consensus_share", s.consensus_share},
                  {"consensus_min_points", s.consensus_min_points},
                  {"recent_seconds", s.recent_seconds},
                  {"surface_tolerance", s.surface_tolerance},
                  {"surface_min_points", s.surface_min_points},
                  {"surface_max_flatness", s.surface_max_flatness},
                  {"register_unreliable", d.register_unreliable},
                  {"map_unreliable", d.map_unreliable},
                  {"window_seconds", d.window.window_seconds},
                  {"window_max_points", d.window.max_points},
                  {"threshold", s.threshold},
                  {"neighbours", s.neighbours},
                  {"search_radius", s.search_radius},
                  {"max_distance", s.normal.max_distance},
                  {"refetch_distance", s.refetch_distance},
                  {"reuse_distance", s.reuse_distance},
                  {"time_scale", s.normal.time_scale},
                  {"min_neighbours", s.normal.min_neighbours},
                  {"min_frames", s.normal.min_frames},
                  {"min_time_std", s.normal.min_time_std},
                  {"max_time_residual_share", s.normal.max_time_residual_share}};
  const SpatialConsistencyConfig& k = l.mapping.consistency;
  j["consistency"] = {
      {"enabled", k.enabled},
      {"eps", k.cluster.eps},
      {"min_neighbours", k.cluster.min_points},
      {"min_cluster_points", k.min_cluster_points},
      {"max_cluster_points", k.max_cluster_points},
      {"max_box_volume", k.max_box_volume},
      {"max_elongation", k.max_elongation},
      {"static_overlap", k.static_overlap},
      {"grow_distance", k.grow_distance < 0 ? nlohmann::ordered_json("auto")
                                            : nlohmann::ordered_json(k.grow_distance)},
      {"long_term_min_scans", k.long_term.min_scans},
      {"long_term_max_sigma", k.long_term.max_sigma},
      {"long_term_max_tilt_deg", k.long_term.max_tilt * kRadToDeg},
      {"long_term_min_depth", k.long_term.min_depth},
      {"voxel_size", k.short_term.voxel_size},
      {"lifetime_seconds", k.short_term.lifetime_seconds},
      {"min_points", k.short_term.min_points},
      {"min_scans", k.short_term.min_scans},
      {"max_range", k.short_term.max_range},
      {"max_voxels", k.short_term.max_voxels}};
  const StaticMapConfig& sm = l.mapping.map;
  j["static_map"] = {{"resolution", sm.resolution},
                     {"removal_voxel", sm.removal_voxel},
                     {"min_spacing", sm.min_spacing},
                     {"full_after", sm.full_after},
                     {"max_points", sm.max_points}};
  return j;
}

}  // namespace stlio::run
