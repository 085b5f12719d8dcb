#include "stlio/sim/sweep_format.hpp"

#include <cmath>
#include <limits>

#include "stlio/io/cloud_build.hpp"

namespace stlio::sim {
namespace {

using io::makeField;
using io::PointFieldType;
using io::setField;

uint32_t nanoseconds(double seconds) { return static_cast<uint32_t>(std::llround(seconds * 1e9)); }

// velodyne_pointcloud's PointXYZIRT layout.
io::PointCloud2Message velodyneCloud(const SimulatedSweep& sweep,
                                     const std::vector<uint32_t>& published) {
  io::PointCloud2Message m = io::makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32),
       makeField("intensity", 12, PointFieldType::kFloat32),
       makeField("ring", 16, PointFieldType::kUInt16),
       makeField("time", 18, PointFieldType::kFloat32)},
      22, static_cast<uint32_t>(published.size()));
  for (size_t i = 0; i < published.size(); ++i) {
    const RayReturn& r = sweep.rays[published[i]];
    setField(m, i, 0, r.point.x());
    setField(m, i, 4, r.point.y());
    setField(m, i, 8, r.point.z());
    setField(m, i, 12, r.intensity);
    setField(m, i, 16, r.firing.ring);
    setField(m, i, 18, static_cast<float>(r.firing.time));
  }
  m.is_dense = true;
  return m;
}

// ouster_ros's legacy point layout: organised rows x columns, non-returns as NaN.
io::PointCloud2Message ousterCloud(const SimulatedSweep& sweep, int rows, int columns) {
  io::PointCloud2Message m = io::makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32),
       makeField("intensity", 16, PointFieldType::kFloat32),
       makeField("t", 20, PointFieldType::kUInt32),
       makeField("reflectivity", 24, PointFieldType::kUInt16),
       makeField("ring", 26, PointFieldType::kUInt16),
       makeField("ambient", 28, PointFieldType::kUInt16),
       makeField("range", 32, PointFieldType::kUInt32)},
      48, static_cast<uint32_t>(columns), static_cast<uint32_t>(rows));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < sweep.rays.size(); ++i) {
    const RayReturn& r = sweep.rays[i];
    setField(m, i, 0, r.returned ? r.point.x() : nan);
    setField(m, i, 4, r.returned ? r.point.y() : nan);
    setField(m, i, 8, r.returned ? r.point.z() : nan);
    setField(m, i, 16, r.intensity);
    setField(m, i, 20, nanoseconds(r.firing.time));
    setField(m, i, 24, static_cast<uint16_t>(r.reflectivity));
    setField(m, i, 26, r.firing.ring);
    setField(m, i, 28, static_cast<uint16_t>(50));
    setField(m, i, 32, r.returned ? static_cast<uint32_t>(std::lround(r.point.norm() * 1000)) : 0u);
  }
  m.is_dense = false;
  return m;
}

// livox_ros_driver2's PointCloud2: x y z intensity tag line, then offset_time or timestamp.
io::PointCloud2Message livoxCloud(const SimulatedSweep& sweep,
                                  const std::vector<uint32_t>& published, bool absolute,
                                  int64_t start_ns) {
  std::vector<io::PointField> fields = {makeField("x", 0, PointFieldType::kFloat32),
                                        makeField("y", 4, PointFieldType::kFloat32),
                                        makeField("z", 8, PointFieldType::kFloat32),
                                        makeField("intensity", 12, PointFieldType::kFloat32),
                                        makeField("tag", 16, PointFieldType::kUInt8),
                                        makeField("line", 17, PointFieldType::kUInt8)};
  fields.push_back(absolute ? makeField("timestamp", 18, PointFieldType::kFloat64)
                            : makeField("offset_time", 18, PointFieldType::kUInt32));
  io::PointCloud2Message m =
      io::makeCloud(fields, absolute ? 26 : 22, static_cast<uint32_t>(published.size()));
  for (size_t i = 0; i < published.size(); ++i) {
    const RayReturn& r = sweep.rays[published[i]];
    setField(m, i, 0, r.point.x());
    setField(m, i, 4, r.point.y());
    setField(m, i, 8, r.point.z());
    setField(m, i, 12, static_cast<float>(r.reflectivity));
    setField(m, i, 16, static_cast<uint8_t>(0));
    setField(m, i, 17, static_cast<uint8_t>(r.firing.ring));
    if (absolute) {
      setField(m, i, 18, (start_ns + static_cast<int64_t>(nanoseconds(r.firing.time))) * 1e-9);
    } else {
      setField(m, i, 18, nanoseconds(r.firing.time));
    }
  }
  m.is_dense = true;
  return m;
}

io::LivoxCustomMessage livoxCustom(const SimulatedSweep& sweep,
                                   const std::vector<uint32_t>& published, int64_t start_ns) {
  io::LivoxCustomMessage m;
  m.timebase = static_cast<uint64_t>(start_ns);
  m.point_num = static_cast<uint32_t>(published.size());
  for (uint32_t index : published) {
    const RayReturn& r = sweep.rays[index];
    io::LivoxPoint p;
    p.offset_time = nanoseconds(r.firing.time);
    p.x = r.point.x();
    p.y = r.point.y();
    p.z = r.point.z();
    p.reflectivity = r.reflectivity;
    p.line = static_cast<uint8_t>(r.firing.ring);
    m.points.push_back(p);
  }
  return m;
}

io::PointCloud2Message labelCloud(const SimulatedSweep& sweep,
                                  const std::vector<uint32_t>& published) {
  io::PointCloud2Message m = io::makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32), makeField("label", 12, PointFieldType::kUInt8),
       makeField("object_id", 14, PointFieldType::kUInt16)},
      16, static_cast<uint32_t>(published.size()));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < published.size(); ++i) {
    const RayReturn& r = sweep.rays[published[i]];
    setField(m, i, 0, r.returned ? r.point.x() : nan);
    setField(m, i, 4, r.returned ? r.point.y() : nan);
    setField(m, i, 8, r.returned ? r.point.z() : nan);
    // Ground truth in the output codes: moving objects DYNAMIC, non-returns FILTERED.
    const uint8_t label = !r.returned ? kFiltered : r.object_id ? kDynamic : kStatic;
    setField(m, i, 12, label);
    setField(m, i, 14, r.object_id);
  }
  return m;
}

}  // namespace

SweepMessages formatSweep(const SensorSpec& sensor, const SimulatedSweep& sweep,
                          int64_t sweep_start_ns) {
  SweepMessages out;
  const bool organised = sensor.format == CloudFormat::kOuster;
  for (uint32_t i = 0; i < sweep.rays.size(); ++i)
    if (organised || sweep.rays[i].returned) out.published.push_back(i);

  io::Header header;
  header.stamp_ns = sweep_start_ns;
  header.frame_id = sensor.frame_id;
  switch (sensor.format) {
    case CloudFormat::kVelodyne:
      out.cloud = velodyneCloud(sweep, out.published);
      break;
    case CloudFormat::kOuster:
      out.cloud = ousterCloud(sweep, organisedRows(sensor), sensor.columns);
      break;
    case CloudFormat::kLivoxOffsetTime:
    case CloudFormat::kLivoxTimestamp:
      out.cloud = livoxCloud(sweep, out.published, sensor.format == CloudFormat::kLivoxTimestamp,
                             sweep_start_ns);
      break;
    case CloudFormat::kLivoxCustomV1:
    case CloudFormat::kLivoxCustomV2:
      out.livox = livoxCustom(sweep, out.published, sweep_start_ns);
      break;
  }
  if (out.cloud) out.cloud->header = header;
  if (out.livox) out.livox->header = header;
  out.labels = labelCloud(sweep, out.published);
  out.labels.header = header;
  return out;
}

}  // namespace stlio::sim
