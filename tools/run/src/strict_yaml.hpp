#pragma once
// Strict YAML access for the sensor configs: every key read is remembered and finish() rejects
// the others, so that a misspelt option is an error naming its path instead of a silently
// ignored line. Values are checked where they are read, and errors name the key path.
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "stlio/run/run_config.hpp"  // ConfigError

namespace stlio::run {

class StrictMap {
 public:
  StrictMap(const YAML::Node& node, std::string path);
  YAML::Node raw(const std::string& key);  // marks the key used; undefined node when absent
  bool has(const std::string& key) const;
  StrictMap child(const std::string& key);

  template <class T>
  T get(const std::string& key, const T& fallback) {
    const YAML::Node n = raw(key);
    if (!n || n.IsNull()) return fallback;
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where(key) + ": cannot read '" + YAML::Dump(n) + "' as the expected type");
    }
  }
  std::string text(const std::string& key, const std::string& fallback);
  double positive(const std::string& key, double fallback);
  double nonNegative(const std::string& key, double fallback);
  int integer(const std::string& key, int fallback, int min, int max);
  std::vector<double> numbers(const std::string& key, size_t count);  // empty when absent

  void finish() const;  // throws ConfigError on keys never read
  std::string where(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace stlio::run
