#include "yaml_reader.hpp"

namespace stlio::sim {

StrictMap::StrictMap(const YAML::Node& node, std::string path)
    : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsMap() && !node_.IsNull())
    throw ScenarioError(path_ + ": expected a map of keys");
}

bool StrictMap::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

YAML::Node StrictMap::raw(const std::string& key) {
  used_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node n = node_[key];
  return n ? n : YAML::Node(YAML::NodeType::Undefined);
}

StrictMap StrictMap::child(const std::string& key) { return StrictMap(raw(key), where(key)); }

double StrictMap::positive(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v > 0)) throw ScenarioError(where(key) + ": must be > 0 (got " + std::to_string(v) + ")");
  return v;
}

double StrictMap::nonNegative(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v >= 0)) throw ScenarioError(where(key) + ": must be >= 0 (got " + std::to_string(v) + ")");
  return v;
}

Eigen::Vector2d StrictMap::vec2(const std::string& key, const Eigen::Vector2d& fallback) {
  const YAML::Node n = raw(key);
  if (!n) return fallback;
  const auto v = get<std::vector<double>>(key, {});
  if (v.size() != 2) throw ScenarioError(where(key) + ": expected [x, y]");
  return {v[0], v[1]};
}

Eigen::Vector3d StrictMap::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  const YAML::Node n = raw(key);
  if (!n) return fallback;
  const auto v = get<std::vector<double>>(key, {});
  if (v.size() != 3) throw ScenarioError(where(key) + ": expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

std::vector<Eigen::Vector2d> StrictMap::points2(const std::string& key) {
  const auto rows = get<std::vector<std::vector<double>>>(key, {});
  std::vector<Eigen::Vector2d> out;
  for (const auto& r : rows) {
    if (r.size() != 2) throw ScenarioError(where(key) + ": every point must be [x, y]");
    out.emplace_back(r[0], r[1]);
  }
  return out;
}

void StrictMap::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!used_.count(key)) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw ScenarioError(where(key) + ": unknown key (known here: " + known + ")");
    }
  }
}

}  // namespace stlio::sim
