#pragma once
// LiDAR models: when each ray fires and where it points, per sweep, in the LiDAR frame.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace stlio::sim {

enum class SensorModel { kVlp16, kHdl32e, kOs1_64, kOs1_128, kMid360, kAvia };

// What the driver publishes, as real drivers do.
enum class CloudFormat {
  kVelodyne,         // PointCloud2 x y z intensity ring time(f32 s), returns only
  kOuster,           // PointCloud2 organised rows x columns, t (u32 ns), NaN non-returns
  kLivoxCustomV1,    // livox_ros_driver/CustomMsg
  kLivoxCustomV2,    // livox_ros_driver2/CustomMsg
  kLivoxOffsetTime,  // PointCloud2 x y z intensity tag line offset_time (u32 ns)
  kLivoxTimestamp,   // PointCloud2 x y z intensity tag line timestamp (f64 absolute s)
};

struct SensorSpec {
  SensorModel model = SensorModel::kVlp16;
  std::string name = "vlp16";
  double rate = 10.0;         // sweeps per second
  double range_min = 0.5;     // m; closer returns are lost (blind zone)
  double range_max = 100.0;   // m
  double range_sigma = 0.02;  // m, Gaussian range noise
  double dropout = 0.005;     // probability that a ray with a surface returns nothing
  int columns = 1024;         // Ouster horizontal resolution (512, 1024, 2048)
  CloudFormat format = CloudFormat::kVelodyne;
  Eigen::Isometry3d body_T_lidar = Eigen::Isometry3d::Identity();  // LiDAR pose in IMU frame
  std::string points_topic = "/velodyne_points";
  std::string imu_topic = "/imu/data";
  std::string frame_id = "velodyne";
  bool imu_in_g = false;  // Livox built-in IMUs report g
};

struct Firing {
  double time = 0;            // s since sweep start
  Eigen::Vector3d direction;  // unit, LiDAR frame
  uint16_t ring = 0;          // Velodyne: 0 = lowest beam; Ouster: row, 0 = top; Livox: line
  uint32_t column = 0;        // Ouster column (organised layout)
};

SensorModel parseSensorModel(const std::string& name);  // throws std::invalid_argument
std::string sensorModelName(SensorModel model);
SensorSpec defaultSensorSpec(SensorModel model);
CloudFormat parseCloudFormat(const std::string& name);  // throws std::invalid_argument

// Rows of the organised Ouster image (0 for unorganised sensors).
int organisedRows(const SensorSpec& spec);
// All firings of sweep `sweep_index`, in the order the driver emits points. Livox patterns
// depend on the sweep index (non-repetitive); spinning sensors repeat every sweep.
std::vector<Firing> sweepFirings(const SensorSpec& spec, uint64_t sweep_index);

}  // namespace stlio::sim
