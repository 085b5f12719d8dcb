#include "stlio/run/label_cloud.hpp"

#include <limits>
#include <optional>

#include "stlio/core/lio.hpp"
#include "stlio/io/cloud_build.hpp"
#include "stlio/io/cloud_layout.hpp"

namespace stlio::run {
namespace {

io::PointCloud2Message emptyLabelCloud(const io::Header& header, uint32_t width, uint32_t height) {
  io::PointCloud2Message out =
      io::makeCloud({io::makeField("x", 0, io::PointFieldType::kFloat32),
                     io::makeField("y", 4, io::PointFieldType::kFloat32),
                     io::makeField("z", 8, io::PointFieldType::kFloat32),
                     io::makeField("label", kLabelOffset, io::PointFieldType::kUInt8)},
                    kLabelPointStep, width, height);
  out.header = header;
  out.is_dense = false;  // the input's NaN points are kept
  for (size_t i = 0; i < size_t{width} * height; ++i)
    out.data[i * kLabelPointStep + kLabelOffset] = kFiltered;
  return out;
}

void setXyz(io::PointCloud2Message& out, size_t i, float x, float y, float z) {
  io::setField<float>(out, i, 0, x);
  io::setField<float>(out, i, 4, y);
  io::setField<float>(out, i, 8, z);
}

}  // namespace

io::PointCloud2Message labelCloudFrom(const io::PointCloud2Message& input) {
  std::optional<io::CloudLayout> layout;
  try {
    layout.emplace(input);
  } catch (const io::DecodeError&) {
    // Unreadable layout: the point count is still width x height if the data could hold it
    // (at least one byte per point), else nothing trustworthy is left but the header.
    const uint32_t count = inputPointCount(input);
    if (count == 0 && uint64_t{input.width} * input.height != 0)
      return emptyLabelCloud(input.header, 0, 1);
    io::PointCloud2Message out = emptyLabelCloud(input.header, input.width, input.height);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (size_t i = 0; i < count; ++i) setXyz(out, i, nan, nan, nan);
    return out;
  }
  io::PointCloud2Message out = emptyLabelCloud(input.header, input.width, input.height);
  const io::FieldAccess x = *layout->field("x");
  const io::FieldAccess y = *layout->field("y");
  const io::FieldAccess z = *layout->field("z");
  for (size_t i = 0; i < layout->pointCount(); ++i) {
    const uint8_t* p = layout->point(i);
    setXyz(out, i, x.asFloat(p), y.asFloat(p), z.asFloat(p));
  }
  return out;
}

io::PointCloud2Message labelCloudFrom(const io::LivoxCustomMessage& input) {
  io::PointCloud2Message out =
      emptyLabelCloud(input.header, static_cast<uint32_t>(input.points.size()), 1);
  for (size_t i = 0; i < input.points.size(); ++i) {
    const io::LivoxPoint& p = input.points[i];
    setXyz(out, i, p.x, p.y, p.z);
  }
  return out;
}

uint32_t inputPointCount(const io::PointCloud2Message& input) {
  const uint64_t count = uint64_t{input.width} * input.height;
  return count <= input.data.size() ? static_cast<uint32_t>(count) : 0u;
}

uint32_t inputPointCount(const io::LivoxCustomMessage& input) {
  return static_cast<uint32_t>(input.points.size());
}

uint32_t labelPointCount(const io::PointCloud2Message& label_cloud) {
  return label_cloud.width * label_cloud.height;
}

bool setLabels(io::PointCloud2Message& label_cloud, const std::vector<uint8_t>& labels) {
  const size_t count = labelPointCount(label_cloud);
  const bool ok = labels.size() == count;
  for (size_t i = 0; i < count; ++i)
    label_cloud.data[i * kLabelPointStep + kLabelOffset] = ok ? labels[i] : uint8_t{kFiltered};
  return ok;
}

}  // namespace stlio::run
