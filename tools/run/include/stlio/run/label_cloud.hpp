#pragma once
// The /stlio/labels message of one input scan: the input's points in input order (same height
// and width, so organised clouds stay organised) with x, y, z float32 copied bit-exactly (NaN
// kept) and a uint8 `label`. Built when the scan arrives, labelled when its result is ready.
#include <cstdint>
#include <vector>

#include "stlio/io/messages.hpp"

namespace stlio::run {

// Layout: x @0, y @4, z @8 (float32), label @12 (uint8), 3 zero bytes of padding: point_step 16
// keeps every float aligned for readers that cast.
constexpr uint32_t kLabelOffset = 12;
constexpr uint32_t kLabelPointStep = 16;

// Every label starts as FILTERED, so a scan that never gets a result is still complete. A cloud
// whose layout cannot be read (the decode error being about the layout) keeps its header, height
// and width with NaN coordinates, or no points when width x height exceeds its data bytes.
io::PointCloud2Message labelCloudFrom(const io::PointCloud2Message& input);
io::PointCloud2Message labelCloudFrom(const io::LivoxCustomMessage& input);

uint32_t labelPointCount(const io::PointCloud2Message& label_cloud);
// The points of an input cloud as its labels count them: width x height, or 0 when the data could
// not hold that many at one byte each (a layout whose sizes lie). The daemon's labels and the
// label clouds built here agree on it.
uint32_t inputPointCount(const io::PointCloud2Message& input);
uint32_t inputPointCount(const io::LivoxCustomMessage& input);

// labels: one per point (ScanResult::labels). Returns false (and writes FILTERED everywhere)
// when the count does not match the cloud's.
bool setLabels(io::PointCloud2Message& label_cloud, const std::vector<uint8_t>& labels);

}  // namespace stlio::run
