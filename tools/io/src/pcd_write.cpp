// Binary PCD writer. Written by hand rather than with pcl::PCDWriter, whose header generator
// prints the VIEWPOINT from floats with the stream's default 6 significant digits: a pose at
// x = 1234.5678 m would come back as 1234.57 m, and benchmark viewpoints must not move.
#include <charconv>
#include <fstream>
#include <stdexcept>

#include "stlio/io/cloud_build.hpp"
#include "stlio/io/pcd.hpp"

namespace stlio::io {
namespace {

std::string number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string header(size_t count, const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  const std::string n = std::to_string(count);
  return "# .PCD v0.7 - Point Cloud Data file format\n"
         "VERSION 0.7\n"
         "FIELDS x y z intensity\n"
         "SIZE 4 4 4 4\n"
         "TYPE F F F F\n"
         "COUNT 1 1 1 1\n"
         "WIDTH " +
         n + "\n" +
         "HEIGHT 1\n"
         "VIEWPOINT " +
         number(t.x()) + " " + number(t.y()) + " " + number(t.z()) + " " + number(q.w()) + " " +
         number(q.x()) + " " + number(q.y()) + " " + number(q.z()) + "\n" + "POINTS " + n + "\n" +
         "DATA binary\n";
}

}  // namespace

void writePcd(const std::string& path, const std::vector<PcdPoint>& points,
              const Eigen::Vector3d& viewpoint_position,
              const Eigen::Quaterniond& viewpoint_orientation) {
  const std::string text = header(points.size(), viewpoint_position, viewpoint_orientation);
  std::vector<uint8_t> data(points.size() * 16);
  for (size_t i = 0; i < points.size(); ++i) {
    const float values[4] = {points[i].x, points[i].y, points[i].z, points[i].intensity};
    for (size_t k = 0; k < 4; ++k) {
      detail::copyLittleEndian(&data[i * 16 + k * 4], reinterpret_cast<const uint8_t*>(&values[k]),
                               4);
    }
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot create PCD file '" + path + "'");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) throw std::runtime_error("error while writing PCD file '" + path + "'");
}

}  // namespace stlio::io
