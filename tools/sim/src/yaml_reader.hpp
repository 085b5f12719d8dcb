#pragma once
// Strict YAML access: every key read is remembered, and finish() rejects any key that was not,
// so that a misspelt option is an error instead of a silently ignored line.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace stlio::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StrictMap {
 public:
  StrictMap(const YAML::Node& node, std::string path);
  bool has(const std::string& key) const;
  YAML::Node raw(const std::string& key);  // marks the key used; undefined node when absent
  StrictMap child(const std::string& key);

  template <class T>
  T get(const std::string& key, const T& fallback) {
    const YAML::Node n = raw(key);
    if (!n) return fallback;
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw ScenarioError(where(key) + ": cannot read '" + YAML::Dump(n) +
                          "' as the expected type");
    }
  }
  double positive(const std::string& key, double fallback);
  double nonNegative(const std::string& key, double fallback);
  Eigen::Vector2d vec2(const std::string& key, const Eigen::Vector2d& fallback);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback);
  std::vector<Eigen::Vector2d> points2(const std::string& key);
  // Calls fn for every element of a sequence of maps.
  template <class Fn>
  void forEach(const std::string& key, Fn fn) {
    const YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsSequence()) throw ScenarioError(where(key) + ": expected a list");
    for (size_t i = 0; i < n.size(); ++i) {
      StrictMap item(n[i], where(key) + "[" + std::to_string(i) + "]");
      fn(item);
      item.finish();
    }
  }
  void finish() const;  // throws on keys never read
  std::string where(const std::string& key) const { return path_ + "." + key; }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace stlio::sim
