#pragma once
// Helpers of the file-level eval tests: a fresh folder per test, label clouds as the runner and
// the simulator write them.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::eval::test {

// STLIO_TEST_DATA_DIR/eval/<name>, emptied.
std::filesystem::path freshDir(const std::string& name);

struct LabelledPoint {
  float x = 0.f, y = 0.f, z = 0.f;
  uint8_t label = 0;
  uint16_t object_id = 0;
};

// /stlio/labels layout: x y z float32 @0 4 8, label uint8 @12, point_step 16 (padding).
io::PointCloud2Message outputLabelCloud(int64_t stamp_ns, const std::vector<LabelledPoint>& pts);
// /gt/labels layout: x y z float32, label uint8 @12, object_id uint16 @14, point_step 16.
io::PointCloud2Message gtLabelCloud(int64_t stamp_ns, const std::vector<LabelledPoint>& pts);

}  // namespace stlio::eval::test
