#pragma once
// Strict YAML access: every key read is remembered, and finish() rejects any key that was not,
// so that a misspelt option is an error naming its path instead of a silently ignored line.
// Values are checked where they are read. A null value (`key:` or `key: ~`) counts as absent,
// so that an emptied line means "use the default". Every error is a YamlError.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

#include "stlio/yaml/yaml_error.hpp"

namespace stlio::yaml {

class StrictMap {
 public:
  // `path` prefixes every key in messages; empty for the top level of a document.
  StrictMap(const YAML::Node& node, std::string path);

  // Marks the key known, so that finish() accepts it even when it is null (absent here).
  bool has(const std::string& key);
  YAML::Node raw(const std::string& key);  // marks the key used; undefined node when absent
  StrictMap child(const std::string& key);

  template <class T>
  T get(const std::string& key, const T& fallback) {
    const YAML::Node n = raw(key);
    if (!n || n.IsNull()) return fallback;
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw YamlError(where(key) + ": cannot read '" + YAML::Dump(n) + "' as the expected type");
    }
  }
  std::string text(const std::string& key, const std::string& fallback);  // a scalar only
  double positive(const std::string& key, double fallback);               // finite, > 0
  double nonNegative(const std::string& key, double fallback);            // finite, >= 0
  int integer(const std::string& key, int fallback, int min, int max);    // in [min, max]
  // Exactly `count` finite numbers; empty when absent.
  std::vector<double> numbers(const std::string& key, size_t count);
  Eigen::Vector2d vec2(const std::string& key, const Eigen::Vector2d& fallback);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback);
  std::vector<Eigen::Vector2d> points2(const std::string& key);  // [[x, y], ...]; empty if absent

  // Calls fn(StrictMap&) for every element of a sequence of maps, each named key[i] in
  // messages and finished after fn, so that an unknown key names the element it is in.
  template <class Fn>
  void forEach(const std::string& key, Fn fn) {
    const YAML::Node n = raw(key);
    if (!n || n.IsNull()) return;
    if (!n.IsSequence()) throw YamlError(where(key) + ": expected a list");
    for (size_t i = 0; i < n.size(); ++i) {
      StrictMap item(n[i], where(key) + "[" + std::to_string(i) + "]");
      fn(item);
      item.finish();
    }
  }

  void finish() const;  // throws on keys never read, listing the ones that were
  std::string where(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace stlio::yaml
