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

// Limits on the input that stliod checks (daemon/README.md, "Input checks"); the offline runner
// does not apply them.
struct InputLimits {
  uint32_t max_cloud_points = 1'000'000;  // a larger cloud is refused
  double max_stamp_jump = 5.0;            // s; a later stamp is held until the next one confirms it
  double max_clock_offset = 1.0;          // s between a cloud's stamp and the newest IMU sample's
  double imu_accel_range = 16 * 9.80665;  // m/s^2, the IMU's full scale (key in g)
  double imu_gyro_range = 2000 * 3.14159265358979323846 / 180;  // rad/s (key in deg/s)
};

struct InputConfig {
  std::string imu_topic;     // empty: the bag's only sensor_msgs/Imu topic
  std::string points_topic;  // empty: the bag's only PointCloud2 / Livox CustomMsg topic
  AccelUnit accel_unit = AccelUnit::kMetersPerSecondSquared;
  io::CloudDecodeOptions decode;  // time convention, stamp position, azimuth sweep
  InputLimits limits;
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
// The text of a config file; ConfigError naming `what` and the path when it cannot be read, is
// not a regular file (a directory, a device, a FIFO: /dev/zero would never end) or is larger
// than any config (1 MB).
std::string readConfigFile(const std::string& path, const std::string& what);

const char* accelUnitName(AccelUnit unit);  // "m/s^2" or "g"
// "off" / "sequential" / "joint"; throws ConfigError naming `where` otherwise.
DynamicMode parseDynamicMode(const std::string& text, const std::string& where);

}  // namespace stlio::run
