#include "strict_yaml.hpp"

#include <cmath>
#include <sstream>

namespace stlio::run {
namespace {

std::string show(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

StrictMap::StrictMap(const YAML::Node& node, std::string path)
    : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsMap() && !node_.IsNull())
    throw ConfigError((path_.empty() ? std::string("top level") : path_) +
                      ": expected a map of keys");
}

std::string StrictMap::where(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool StrictMap::has(const std::string& key) const {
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
  if (!n.IsScalar()) throw ConfigError(where(key) + ": expected a string");
  return n.Scalar();
}

double StrictMap::positive(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v > 0) || !std::isfinite(v))
    throw ConfigError(where(key) + ": must be a finite number > 0 (got " + show(v) + ")");
  return v;
}

double StrictMap::nonNegative(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v >= 0) || !std::isfinite(v))
    throw ConfigError(where(key) + ": must be a finite number >= 0 (got " + show(v) + ")");
  return v;
}

int StrictMap::integer(const std::string& key, int fallback, int min, int max) {
  const int v = get<int>(key, fallback);
  if (v < min || v > max)
    throw ConfigError(where(key) + ": must be an integer in [" + std::to_string(min) + ", " +
                      std::to_string(max) + "] (got " + std::to_string(v) + ")");
  return v;
}

std::vector<double> StrictMap::numbers(const std::string& key, size_t count) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return {};
  const auto v = get<std::vector<double>>(key, {});
  if (v.size() != count)
    throw ConfigError(where(key) + ": expected a list of " + std::to_string(count) +
                      " numbers (got " + std::to_string(v.size()) + ")");
  for (double x : v) {
    if (!std::isfinite(x)) throw ConfigError(where(key) + ": every number must be finite");
  }
  return v;
}

void StrictMap::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!used_.count(key)) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(where(key) + ": unknown key (known here: " + known + ")");
    }
  }
}

}  // namespace stlio::run
