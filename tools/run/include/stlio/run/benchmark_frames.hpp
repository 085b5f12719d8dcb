#pragma once
// Input in the static-map benchmark's frame format (reference/NOTES.md): a folder of
// pcd/NNNNNN.pcd frames already in the world frame, the sensor pose in each VIEWPOINT line.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "stlio/core/scan.hpp"
#include "stlio/io/messages.hpp"

namespace stlio::run {

// DIR/pcd/NNN.pcd, or DIR/NNN.pcd when DIR has no pcd/ folder (numbered names only: not
// gt_cloud.pcd), sorted by name. Throws
// std::runtime_error naming the folder when there are none.
std::vector<std::string> listBenchmarkFrames(const std::string& dir);

struct BenchmarkFrame {
  Scan scan;  // the points in the sensor frame of the viewpoint, all at the frame's time
  io::PointCloud2Message label_cloud;  // for outputs.bag: the frame's points as stored (world)
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();  // the VIEWPOINT
};

// Frame `index` of the sequence, stamped 1 + index x period (s). Non-finite points are FILTERED.
// Throws std::runtime_error naming the file (unreadable PCD, no, non-finite or non-unit
// VIEWPOINT).
BenchmarkFrame readBenchmarkFrame(const std::string& path, uint64_t index, double period);

}  // namespace stlio::run
