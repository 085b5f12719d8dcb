#include "stlio/run/benchmark_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "stlio/io/cloud_build.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/run/label_cloud.hpp"

namespace stlio::run {

namespace fs = std::filesystem;

std::vector<std::string> listBenchmarkFrames(const std::string& dir) {
  std::error_code ec;
  fs::path folder = fs::path(dir) / "pcd";
  if (!fs::is_directory(folder, ec)) folder = dir;
  std::vector<std::string> frames;
  // Frames are numbered (NNNNNN.pcd): gt_cloud.pcd or a map beside them is not a frame.
  const auto numbered = [](const fs::path& p) {
    const std::string stem = p.stem().string();
    return !stem.empty() &&
           std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file() && e.path().extension() == ".pcd" && numbered(e.path()))
      frames.push_back(e.path().string());
  if (ec) throw std::runtime_error("cannot list '" + folder.string() + "': " + ec.message());
  if (frames.empty())
    throw std::runtime_error("no .pcd frames in '" + folder.string() +
                             "' (expected the benchmark layout DIR/pcd/NNNNNN.pcd, numbered)");
  std::sort(frames.begin(), frames.end());
  return frames;
}

BenchmarkFrame readBenchmarkFrame(const std::string& path, uint64_t index, double period) {
  const io::PcdCloud cloud = io::readPcd(path);
  if (!cloud.has_viewpoint)
    throw std::runtime_error(path +
                             ": no VIEWPOINT line (the benchmark frames carry the sensor "
                             "pose there; without it the ranges would be from the origin)");
  const Eigen::Quaterniond& q = cloud.viewpoint_orientation;
  if (!cloud.viewpoint_position.allFinite() || !q.coeffs().allFinite() ||
      std::abs(q.norm() - 1.0) > 1e-3)
    throw std::runtime_error(path +
                             ": the VIEWPOINT is not a pose (tx ty tz qw qx qy qz with a "
                             "unit quaternion)");
  BenchmarkFrame f;
  f.world_T_sensor.linear() = q.normalized().toRotationMatrix();
  f.world_T_sensor.translation() = cloud.viewpoint_position;
  const double time = 1.0 + double(index) * period;  // ROS bags refuse stamp 0
  const int64_t stamp_ns = std::llround(time * 1e9);
  const uint32_t n = static_cast<uint32_t>(cloud.points.size());

  io::PointCloud2Message input =
      io::makeCloud({io::makeField("x", 0, io::PointFieldType::kFloat32),
                     io::makeField("y", 4, io::PointFieldType::kFloat32),
                     io::makeField("z", 8, io::PointFieldType::kFloat32)},
                    12, n);
  input.header.stamp_ns = stamp_ns;
  input.header.frame_id = "world";
  f.scan.header_stamp_ns = stamp_ns;
  f.scan.start_time = f.scan.end_time = time;
  f.scan.input_point_count = n;
  const Eigen::Isometry3d sensor_T_world = f.world_T_sensor.inverse();
  for (uint32_t i = 0; i < n; ++i) {
    const io::PcdPoint& p = cloud.points[i];
    std::memcpy(&input.data[size_t{i} * 12], &p.x, 4);
    std::memcpy(&input.data[size_t{i} * 12 + 4], &p.y, 4);
    std::memcpy(&input.data[size_t{i} * 12 + 8], &p.z, 4);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d s = sensor_T_world * Eigen::Vector3d(p.x, p.y, p.z);
    ScanPoint& sp = f.scan.points.emplace_back();
    sp.x = static_cast<float>(s.x());
    sp.y = static_cast<float>(s.y());
    sp.z = static_cast<float>(s.z());
    sp.intensity = p.intensity;
    sp.index = i;
  }
  f.label_cloud = labelCloudFrom(input);
  return f;
}

}  // namespace stlio::run
