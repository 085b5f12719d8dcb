#include "eval_test_files.hpp"

#include "stlio/io/cloud_build.hpp"

namespace stlio::eval::test {
namespace {

io::PointCloud2Message labelCloud(int64_t stamp_ns, const std::vector<LabelledPoint>& pts,
                                  bool with_ids) {
  std::vector<io::PointField> fields = {io::makeField("x", 0, io::PointFieldType::kFloat32),
                                        io::makeField("y", 4, io::PointFieldType::kFloat32),
                                        io::makeField("z", 8, io::PointFieldType::kFloat32),
                                        io::makeField("label", 12, io::PointFieldType::kUInt8)};
  if (with_ids) fields.push_back(io::makeField("object_id", 14, io::PointFieldType::kUInt16));
  io::PointCloud2Message cloud = io::makeCloud(fields, 16, static_cast<uint32_t>(pts.size()));
  cloud.header.stamp_ns = stamp_ns;
  cloud.header.frame_id = "lidar";
  for (size_t i = 0; i < pts.size(); ++i) {
    io::setField(cloud, i, 0, pts[i].x);
    io::setField(cloud, i, 4, pts[i].y);
    io::setField(cloud, i, 8, pts[i].z);
    io::setField(cloud, i, 12, pts[i].label);
    if (with_ids) io::setField(cloud, i, 14, pts[i].object_id);
  }
  return cloud;
}

}  // namespace

std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(STLIO_TEST_DATA_DIR) / "eval" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

io::PointCloud2Message outputLabelCloud(int64_t stamp_ns, const std::vector<LabelledPoint>& pts) {
  return labelCloud(stamp_ns, pts, false);
}

io::PointCloud2Message gtLabelCloud(int64_t stamp_ns, const std::vector<LabelledPoint>& pts) {
  return labelCloud(stamp_ns, pts, true);
}

}  // namespace stlio::eval::test
