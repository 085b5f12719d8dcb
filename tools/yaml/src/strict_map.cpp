#include "stlio/yaml/strict_map.hpp"

#include <cmath>
#include <sstream>

namespace stlio::yaml {
namespace {

// Shortest natural form (-1, 0.05, 1e-09, inf): std::to_string would print 1e-09 as 0.000000.
std::string show(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

StrictMap::StrictMap(const YAML::Node& node, std::string path)
    : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsMap() && !node_.IsNull())
    throw YamlError((path_.empty() ? std::string("top level") : path_) +
                    ": expected a map of keys");
}

std::string StrictMap::where(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool StrictMap::has(const std::string& key) {
  used_.insert(key);
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node StrictMap::raw(const std::string& key) {
  used_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node n = node_[key];
  return n ? n : YAML::Node(YAML::NodeType::Undefined);
}

StrictMap StrictMap::child(const std::string& key) { return StrictMap(raw(key), where(key)); }

std::string StrictMap::text(const std::string& key, const std::string& fallback) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return fallback;
  if (!n.IsScalar()) throw YamlError(where(key) + ": expected a string");
  return n.Scalar();
}

double StrictMap::positive(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v > 0)) throw YamlError(where(key) + ": must be > 0 (got " + show(v) + ")");
  if (!std::isfinite(v)) throw YamlError(where(key) + ": must be finite (got " + show(v) + ")");
  return v;
}

double StrictMap::nonNegative(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v >= 0)) throw YamlError(where(key) + ": must be >= 0 (got " + show(v) + ")");
  if (!std::isfinite(v)) throw YamlError(where(key) + ": must be finite (got " + show(v) + ")");
  return v;
}

int StrictMap::integer(const std::string& key, int fallback, int min, int max) {
  const int v = get<int>(key, fallback);
  if (v < min || v > max)
    throw YamlError(where(key) + ": must be an integer in [" + std::to_string(min) + ", " +
                    std::to_string(max) + "] (got " + std::to_string(v) + ")");
  return v;
}

std::vector<double> StrictMap::numbers(const std::string& key, size_t count) {
  if (!has(key)) return {};
  const auto v = get<std::vector<double>>(key, {});
  if (v.size() != count)
    throw YamlError(where(key) + ": expected a list of " + std::to_string(count) +
                    " numbers (got " + std::to_string(v.size()) + ")");
  for (double x : v) {
    if (!std::isfinite(x)) throw YamlError(where(key) + ": every number must be finite");
  }
  return v;
}

Eigen::Vector2d StrictMap::vec2(const std::string& key, const Eigen::Vector2d& fallback) {
  if (!has(key)) return fallback;
  const auto v = get<std::vector<double>>(key, {});
  if (v.size() != 2) throw YamlError(where(key) + ": expected [x, y]");
  return {v[0], v[1]};
}

Eigen::Vector3d StrictMap::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  if (!has(key)) return fallback;
  const auto v = get<std::vector<double>>(key, {});
  if (v.size() != 3) throw YamlError(where(key) + ": expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

std::vector<Eigen::Vector2d> StrictMap::points2(const std::string& key) {
  const auto rows = get<std::vector<std::vector<double>>>(key, {});
  std::vector<Eigen::Vector2d> out;
  for (const auto& r : rows) {
    if (r.size() != 2) throw YamlError(where(key) + ": every point must be [x, y]");
    out.emplace_back(r[0], r[1]);
  }
  return out;
}

void StrictMap::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {  // `? {a: 1}: ...` and the like: found by fuzz_run_config
      const YAML::Mark mark = kv.first.Mark();
      throw YamlError((path_.empty() ? std::string("top level") : path_) + ": a key at line " +
                      std::to_string(mark.line + 1) + ", column " +
                      std::to_string(mark.column + 1) + " is not a plain name");
    }
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw YamlError(where(key) + ": unknown key (known here: " + known + ")");
    }
  }
}

}  // namespace stlio::yaml
