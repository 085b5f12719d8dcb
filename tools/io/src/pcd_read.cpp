// PCD reader: PCL parses the data section (ascii / binary / binary_compressed, any field types);
// the fields are then read with the same typed access as PointCloud2 clouds.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include "stlio/io/cloud_layout.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/io/point_cloud_decode.hpp"

namespace stlio::io {
namespace {

struct PcdHeader {
  Eigen::Vector3d viewpoint_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond viewpoint_orientation = Eigen::Quaterniond::Identity();
  bool has_viewpoint = false;
};

Eigen::Matrix<double, 7, 1> parseViewpoint(const std::string& path, const std::string& line) {
  Eigen::Matrix<double, 7, 1> v;
  const char* p = line.data() + 9;  // after "VIEWPOINT"
  const char* end = line.data() + line.size();
  for (int k = 0; k < 7; ++k) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    const auto result = std::from_chars(p, end, v[k]);
    if (result.ec != std::errc()) {
      throw std::runtime_error("PCD file '" + path + "': malformed VIEWPOINT line '" + line +
                               "' (expected tx ty tz qw qx qy qz)");
    }
    p = result.ptr;
  }
  return v;
}

// Reads the header up to DATA: checks the entries PCL needs (pcl::PCDReader 1.13 crashes on a
// file that is not a PCD at all, so it only ever sees a plausible header), and re-reads the
// VIEWPOINT in double precision (PCL parses it into floats).
PcdHeader scanHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open PCD file '" + path + "'");
  PcdHeader header;
  std::set<std::string> keys;
  std::string line;
  constexpr int kMaxHeaderLines = 256;
  for (int n = 0; n < kMaxHeaderLines && std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    const std::string key = line.substr(0, line.find_first_of(" \t\r"));
    keys.insert(key);
    if (key == "VIEWPOINT") {
      const Eigen::Matrix<double, 7, 1> v = parseViewpoint(path, line);
      header.viewpoint_position = v.head<3>();
      header.viewpoint_orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
      header.has_viewpoint = true;
    }
    if (key == "DATA") break;
  }
  for (const char* required : {"FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS", "DATA"}) {
    if (keys.count(required) == 0) {
      throw std::runtime_error("PCD file '" + path + "' is not a PCD file: its header has no " +
                               required + " line");
    }
  }
  return header;
}

// pcl::PCLPointCloud2 -> our PointCloud2 shell (data moved, not copied). PCL names padding
// fields "_", possibly several times: they carry nothing and are dropped.
PointCloud2Message toMessage(pcl::PCLPointCloud2& cloud) {
  PointCloud2Message msg;
  msg.height = cloud.height;
  msg.width = cloud.width;
  for (const pcl::PCLPointField& f : cloud.fields) {
    if (f.name == "_") continue;
    msg.fields.push_back({f.name, f.offset, f.datatype, f.count});
  }
  msg.is_bigendian = cloud.is_bigendian != 0;
  msg.point_step = cloud.point_step;
  msg.row_step = cloud.row_step;
  msg.data = std::move(cloud.data);
  return msg;
}

}  // namespace

PcdCloud readPcd(const std::string& path) {
  const PcdHeader header = scanHeader(path);
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  const int rc = reader.read(path, cloud, origin, orientation, version);
  if (rc < 0) {
    throw std::runtime_error("cannot read PCD file '" + path + "' (PCL error " +
                             std::to_string(rc) + ")");
  }
  const PointCloud2Message msg = toMessage(cloud);
  PcdCloud out;
  out.width = msg.width;
  out.height = msg.height;
  try {
    const CloudLayout layout(msg);
    const FieldAccess fx = *layout.field("x");
    const FieldAccess fy = *layout.field("y");
    const FieldAccess fz = *layout.field("z");
    const std::optional<FieldAccess> fi = layout.field("intensity");
    out.has_intensity = fi.has_value();
    out.points.reserve(size_t{msg.width} * msg.height);
    for (uint32_t row = 0; row < msg.height; ++row) {
      for (uint32_t col = 0; col < msg.width; ++col) {
        const uint8_t* p = layout.point(row, col);
        out.points.push_back(
            {fx.asFloat(p), fy.asFloat(p), fz.asFloat(p), fi ? fi->asFloat(p) : 0.f});
      }
    }
  } catch (const DecodeError& e) {
    throw std::runtime_error("PCD file '" + path + "': " + e.what());
  }
  out.viewpoint_position = header.viewpoint_position;
  out.viewpoint_orientation = header.viewpoint_orientation;
  out.has_viewpoint = header.has_viewpoint;
  return out;
}

}  // namespace stlio::io
