#pragma once
// The offline runner's configuration: the estimator's LioConfig plus what the edge needs to read
// a recording (topics, time convention, stamp position, accelerometer unit) and to label its
// outputs (frame ids). Parsed strictly from a sensor YAML (config/sensors/README.md): unknown
// keys and bad values are errors naming the key path. YAML stays here, at the edge, not in core.
#include <string>

#include "stlio/core/imu.hpp"
#include "stlio/core/lio.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "stlio/yaml/yaml_error.hpp"

namespace stlio::run {

// An alias, not a subclass: the strict YAML reader throws YamlError itself, and every
// `catch (const ConfigError&)` must still see those errors.
using ConfigError = yaml::YamlError;

struct InputConfig {
  std::string imu_topic;     // empty: the bag's only sensor_msgs/Imu topic
  std::string points_topic;  // empty: the bag's only PointCloud2 / Livox CustomMsg topic
  AccelUnit accel_unit = AccelUnit::kMetersPerSecondSquared;
  io::CloudDecodeOptions decode;  // time convention, stamp position, azimuth sweep
};

struct OutputConfig {
  std::string odom_frame = "odom";        // nav_msgs/Odometry header.frame_id
  std::string child_frame = "base_link";  // nav_msgs/Odometry child_frame_id (the body = IMU)
};

struct RunConfig {
  std::string name;         // sensor name, informative
  std::string description;  // informative
  InputConfig input;
  OutputConfig output;
  LioConfig lio;
};

// `origin` names the text in error messages (a file path). Throws ConfigError.
RunConfig parseRunConfig(const std::string& yaml_text, const std::string& origin);
RunConfig loadRunConfig(const std::string& path);  // also ConfigError for an unreadable file

const char* accelUnitName(AccelUnit unit);  // "m/s^2" or "g"
// "off" / "sequential" / "joint"; throws ConfigError naming `where` otherwise.
DynamicMode parseDynamicMode(const std::string& text, const std::string& where);

}  // namespace stlio::run
