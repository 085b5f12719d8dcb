#include "stlio/run/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config_json.hpp"

namespace stlio::run {
namespace {

using json = nlohmann::ordered_json;

json statsJson(const std::vector<double>& ms) {
  json j;
  j["median"] = percentile(ms, 50);
  j["p95"] = percentile(ms, 95);
  j["max"] = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  return j;
}

json accelJson(const AccelUnitCheck& c, AccelUnit unit) {
  json j;
  j["configured"] = accelUnitName(unit);
  j["evaluated"] = c.evaluated;
  j["consistent"] = c.consistent;
  j["static_magnitude"] = c.static_magnitude;
  j["message"] = c.message;
  return j;
}

}  // namespace

void StageSamples::add(const StageTimes& t) {
  propagate.push_back(t.propagate);
  undistort.push_back(t.undistort);
  downsample.push_back(t.downsample);
  stability.push_back(t.stability);
  registration.push_back(t.registration);
  map_update.push_back(t.map_update);
  mapping.push_back(t.mapping);
  labels.push_back(t.mapping_parts.labels);
  scc_map.push_back(t.mapping_parts.scc_map);
  static_map.push_back(t.mapping_parts.static_map);
  total.push_back(t.total);
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const size_t index = static_cast<size_t>(std::max(rank, 1.0)) - 1;
  return values[std::min(index, values.size() - 1)];
}

std::string summaryJson(const RunSummary& s) {
  json j;
  j["status"] = s.error.empty() ? "ok" : "error";
  j["error"] = s.error;
  j["input_bag"] = s.bag;
  j["input_kind"] = s.input_kind;
  j["poses_file"] = s.poses_file;
  j["config_file"] = s.config_path;
  j["topics"] = {{"imu", s.topics.imu},
                 {"points", s.topics.points},
                 {"points_type", s.topics.points_datatype}};
  j["scans"] = {{"in", s.scans_in},
                {"processed", s.scans_processed},
                {"with_pose", s.scans_with_pose},
                {"without_pose", s.scans_without_pose},
                {"decode_errors", s.decode_errors},
                {"rejected", s.scans_rejected},
                {"label_count_mismatches", s.label_count_mismatches}};
  j["imu"] = {{"samples", s.imu_samples},
              {"rejected", s.imu_rejected},
              {"accel_unit_check", accelJson(s.accel_check, s.config.input.accel_unit)}};
  json issues = json::object();
  for (const auto& [kind, n] : s.input_issues) issues[kind] = n;
  j["input_issues"] = issues;
  j["final_state"] = toString(s.final_state);
  j["scans_by_state"] = {{"initialising", s.state_counts[0]},
                         {"tracking", s.state_counts[1]},
                         {"degraded", s.state_counts[2]},
                         {"lost", s.state_counts[3]}};
  j["last_estimator_message"] = s.last_message;
  j["labels"] = {{"STATIC", s.label_counts[kStatic]},
                 {"DYNAMIC", s.label_counts[kDynamic]},
                 {"UNRELIABLE", s.label_counts[kUnreliable]},
                 {"FILTERED", s.label_counts[kFiltered]}};
  // Wall-clock figures: the only part of the outputs that changes between identical runs.
  const StaticMapSummary& m = s.static_map;
  j["static_map"] = {{"written", m.written},
                     {"points", m.points},
                     {"version", m.version},
                     {"deltas", m.deltas},
                     {"added_points", m.added_points},
                     {"removed_regions", m.removed_regions},
                     {"refused_points", m.refused_points},
                     {"crowded_points", m.crowded_points},
                     {"full_region_points", m.full_region_points},
                     {"replica_identical", m.replica_identical}};
  j["memory_bytes"] = {{"long_term_map", s.memory.long_term_map},
                       {"temporal_window", s.memory.temporal_window},
                       {"static_map", s.memory.static_map},
                       {"static_map_replica", s.replica_memory}};
  json timing;
  timing["wall_time_s"] = s.wall_seconds;
  timing["ms_per_scan"] = {{"total", statsJson(s.stages.total)},
                           {"propagate", statsJson(s.stages.propagate)},
                           {"undistort", statsJson(s.stages.undistort)},
                           {"downsample", statsJson(s.stages.downsample)},
                           {"stability", statsJson(s.stages.stability)},
                           {"registration", statsJson(s.stages.registration)},
                           {"map_update", statsJson(s.stages.map_update)},
                           {"mapping", statsJson(s.stages.mapping)},
                           {"labels", statsJson(s.stages.labels)},
                           {"scc_map", statsJson(s.stages.scc_map)},
                           {"static_map", statsJson(s.stages.static_map)}};
  j["timing"] = timing;
  j["warnings"] = s.warnings;
  j["config"] = configJson(s.config);
  return j.dump(2) + "\n";
}

}  // namespace stlio::run
