#include "stlio/sim/sensor_model.hpp"

#include <cmath>
#include <stdexcept>

namespace stlio::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d direction(double azimuth, double elevation) {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
          std::sin(elevation)};
}

// Velodyne: columns of simultaneous-ish firings, lasers in firing order (interleaved elevations).
// The sweep is cut at the back (azimuth pi), and the head turns clockwise seen from above.
std::vector<Firing> velodyneFirings(const SensorSpec& spec, const std::vector<double>& elevations,
                                    double laser_interval, double column_period) {
  const double period = 1.0 / spec.rate;
  const int columns = static_cast<int>(period / column_period);
  // Ring = rank of the elevation (0 = lowest), as the ROS driver reports it.
  std::vector<uint16_t> ring(elevations.size());
  for (size_t i = 0; i < elevations.size(); ++i)
    for (double e : elevations) ring[i] += e < elevations[i];
  std::vector<Firing> firings;
  firings.reserve(columns * elevations.size());
  for (int c = 0; c < columns; ++c) {
    for (size_t l = 0; l < elevations.size(); ++l) {
      Firing f;
      f.time = c * column_period + l * laser_interval;
      f.direction = direction(M_PI - 2 * M_PI * f.time / period, elevations[l] * kDeg);
      f.ring = ring[l];
      f.column = c;
      firings.push_back(f);
    }
  }
  return firings;
}

std::vector<Firing> ousterFirings(const SensorSpec& spec, int rows, double fov_deg) {
  const double period = 1.0 / spec.rate;
  // Beams are staggered in azimuth in groups of four, as on OS1 hardware.
  const double stagger[4] = {3.1 * kDeg, 0.9 * kDeg, -1.3 * kDeg, -3.5 * kDeg};
  std::vector<Firing> firings;
  firings.reserve(static_cast<size_t>(rows) * spec.columns);
  for (int r = 0; r < rows; ++r) {  // row-major image: row 0 is the top beam
    const double elevation = (0.5 * fov_deg - r * fov_deg / (rows - 1)) * kDeg;
    for (int c = 0; c < spec.columns; ++c) {
      Firing f;
      f.time = c * period / spec.columns;  // a whole column shares one timestamp
      f.direction = direction(M_PI - 2 * M_PI * c / spec.columns + stagger[r % 4], elevation);
      f.ring = static_cast<uint16_t>(r);
      f.column = static_cast<uint32_t>(c);
      firings.push_back(f);
    }
  }
  return firings;
}

// Avia: a rosette from two counter-rotating prisms (incommensurate rates, so the pattern never
// repeats), six lasers in a vertical fan, clipped to the 70.4 x 77.2 degree field of view.
std::vector<Firing> aviaFirings(const SensorSpec& spec, uint64_t sweep) {
  const double point_rate = 240000.0, period = 1.0 / spec.rate;
  const int count = static_cast<int>(point_rate * period);
  const double w1 = 2 * M_PI * 61.7, w2 = 2 * M_PI * 43.1, radius = 38.6 * kDeg;
  std::vector<Firing> firings;
  firings.reserve(count);
  for (int j = 0; j < count; ++j) {
    const double t = j / point_rate, abs_t = sweep * period + t;
    const int line = j % 6;
    const double u = 0.5 * radius * (std::cos(w1 * abs_t) + std::cos(w2 * abs_t));
    const double v =
        0.5 * radius * (std::sin(w1 * abs_t) - std::sin(w2 * abs_t)) + (line - 2.5) * 0.8 * kDeg;
    if (std::abs(u) > 35.2 * kDeg || std::abs(v) > 38.6 * kDeg) continue;
    Firing f;
    f.time = t;
    f.direction = direction(u, v);
    f.ring = static_cast<uint16_t>(line);
    firings.push_back(f);
  }
  return firings;
}

// Mid-360: four lasers on a spinning head, each sweeping elevation between -7 and 52 degrees at
// a rate incommensurate with the spin, so that coverage fills in over successive sweeps.
std::vector<Firing> mid360Firings(const SensorSpec& spec, uint64_t sweep) {
  const double point_rate = 200000.0, period = 1.0 / spec.rate;
  const int count = static_cast<int>(point_rate * period);
  const double spin = 2 * M_PI * 10.0, nod = 2 * M_PI * 217.3;
  const double el_centre = 22.5 * kDeg, el_half = 29.5 * kDeg;
  std::vector<Firing> firings;
  firings.reserve(count);
  for (int j = 0; j < count; ++j) {
    const double t = j / point_rate, abs_t = sweep * period + t;
    const int line = j % 4;
    Firing f;
    f.time = t;
    f.direction = direction(spin * abs_t + line * 0.5 * M_PI,
                            el_centre + el_half * std::sin(nod * abs_t + line * 1.3));
    f.ring = static_cast<uint16_t>(line);
    firings.push_back(f);
  }
  return firings;
}

}  // namespace

SensorModel parseSensorModel(const std::string& name) {
  if (name == "vlp16") return SensorModel::kVlp16;
  if (name == "hdl32e") return SensorModel::kHdl32e;
  if (name == "os1-64") return SensorModel::kOs1_64;
  if (name == "os1-128") return SensorModel::kOs1_128;
  if (name == "mid360") return SensorModel::kMid360;
  if (name == "avia") return SensorModel::kAvia;
  throw std::invalid_argument("unknown sensor model '" + name +
                              "' (known: vlp16, hdl32e, os1-64, os1-128, mid360, avia)");
}

std::string sensorModelName(SensorModel model) {
  switch (model) {
    case SensorModel::kVlp16:
      return "vlp16";
    case SensorModel::kHdl32e:
      return "hdl32e";
    case SensorModel::kOs1_64:
      return "os1-64";
    case SensorModel::kOs1_128:
      return "os1-128";
    case SensorModel::kMid360:
      return "mid360";
    case SensorModel::kAvia:
      return "avia";
  }
  return "?";
}

CloudFormat parseCloudFormat(const std::string& name) {
  if (name == "velodyne") return CloudFormat::kVelodyne;
  if (name == "ouster") return CloudFormat::kOuster;
  if (name == "livox_custom") return CloudFormat::kLivoxCustomV1;
  if (name == "livox2_custom") return CloudFormat::kLivoxCustomV2;
  if (name == "livox_offset_time") return CloudFormat::kLivoxOffsetTime;
  if (name == "livox_timestamp") return CloudFormat::kLivoxTimestamp;
  throw std::invalid_argument("unknown cloud format '" + name +
                              "' (known: velodyne, ouster, livox_custom, livox2_custom, "
                              "livox_offset_time, livox_timestamp)");
}

SensorSpec defaultSensorSpec(SensorModel model) {
  SensorSpec s;
  s.model = model;
  s.name = sensorModelName(model);
  s.body_T_lidar.translation() = Eigen::Vector3d(0.05, 0.0, 0.12);
  switch (model) {
    case SensorModel::kVlp16:
    case SensorModel::kHdl32e:
      s.range_min = model == SensorModel::kVlp16 ? 0.5 : 1.0;
      s.range_sigma = 0.02;
      break;
    case SensorModel::kOs1_64:
    case SensorModel::kOs1_128:
      s.format = CloudFormat::kOuster;
      s.range_min = 0.5;
      s.range_max = 120.0;
      s.range_sigma = 0.015;
      s.points_topic = "/ouster/points";
      s.imu_topic = "/ouster/imu";
      s.frame_id = "os_sensor";
      break;
    case SensorModel::kMid360:
    case SensorModel::kAvia:
      s.format =
          model == SensorModel::kMid360 ? CloudFormat::kLivoxCustomV2 : CloudFormat::kLivoxCustomV1;
      s.range_min = 0.2;
      s.range_max = model == SensorModel::kMid360 ? 40.0 : 200.0;
      s.range_sigma = 0.02;
      s.dropout = 0.01;
      s.points_topic = "/livox/lidar";
      s.imu_topic = "/livox/imu";
      s.frame_id = "livox_frame";
      s.imu_in_g = true;
      // The Livox IMU sits a few centimetres from the optical centre.
      s.body_T_lidar.translation() = Eigen::Vector3d(0.04165, 0.02326, -0.0284);
      break;
  }
  return s;
}

int organisedRows(const SensorSpec& spec) {
  if (spec.model == SensorModel::kOs1_64) return 64;
  if (spec.model == SensorModel::kOs1_128) return 128;
  return 0;
}

std::vector<Firing> sweepFirings(const SensorSpec& spec, uint64_t sweep_index) {
  switch (spec.model) {
    case SensorModel::kVlp16: {
      // Firing order -15, 1, -13, 3, ..., -1, 15 as on the VLP-16; 55.296 us per column.
      std::vector<double> elevations;
      for (int i = 0; i < 16; ++i) elevations.push_back(i % 2 == 0 ? -15.0 + i : i);
      return velodyneFirings(spec, elevations, 2.304e-6, 55.296e-6);
    }
    case SensorModel::kHdl32e: {
      std::vector<double> elevations;
      for (int i = 0; i < 32; ++i)
        elevations.push_back(i % 2 == 0 ? -30.67 + (i / 2) * 1.333 : -9.33 + (i / 2) * 1.333);
      return velodyneFirings(spec, elevations, 1.152e-6, 46.08e-6);
    }
    case SensorModel::kOs1_64:
      return ousterFirings(spec, 64, 33.2);
    case SensorModel::kOs1_128:
      return ousterFirings(spec, 128, 45.0);
    case SensorModel::kAvia:
      return aviaFirings(spec, sweep_index);
    case SensorModel::kMid360:
      return mid360Firings(spec, sweep_index);
  }
  return {};
}

}  // namespace stlio::sim
