// The public CloudLayout on its own: reads by row/column and by flat index, and the descriptions
// its users put into error messages. The layout's rejections are covered through
// decodePointCloud2 in test_decode_malformed.cpp; the two cases here are the ones the evaluator
// relies on.
#include <catch2/catch.hpp>
#include <type_traits>

#include "stlio/io/cloud_build.hpp"
#include "stlio/io/cloud_layout.hpp"
#include "thrown_message.hpp"

namespace {

using namespace stlio::io;
using Catch::Matchers::Contains;
using stlio::io::test::thrownMessage;

// A layout points into its cloud: built from a temporary it would dangle.
static_assert(!std::is_constructible_v<CloudLayout, PointCloud2Message>);
static_assert(std::is_constructible_v<CloudLayout, const PointCloud2Message&>);

}  // namespace

TEST_CASE("fields are read through offsets, padded rows and either byte order", "[io][layout]") {
  // 2 x 2 organised cloud, label first, x y z after padding, 4 padding bytes per row.
  PointCloud2Message cloud = makeCloud(
      {makeField("label", 0, PointFieldType::kUInt8), makeField("x", 4, PointFieldType::kFloat32),
       makeField("y", 8, PointFieldType::kFloat32), makeField("z", 12, PointFieldType::kFloat32),
       makeField("id", 16, PointFieldType::kUInt16)},
      20, 2, 2, 4);
  for (size_t i = 0; i < 4; ++i) {
    setField(cloud, i, 0, static_cast<uint8_t>(i + 1));
    setField(cloud, i, 4, 0.5f * static_cast<float>(i));
    setField(cloud, i, 16, static_cast<uint16_t>(300 + i));
  }
  const CloudLayout layout(cloud);
  CHECK(layout.pointCount() == 4);
  // The flat index is row-major and skips the row padding.
  CHECK(layout.point(2) == layout.point(1, 0));
  CHECK(layout.point(3) == layout.point(1, 1));
  CHECK(layout.point(2) == cloud.data.data() + cloud.row_step);

  const FieldAccess label = *layout.field("label");
  const FieldAccess x = *layout.field("x");
  const FieldAccess id = *layout.field("id");
  CHECK(label.isInteger());
  CHECK(id.isInteger());
  CHECK_FALSE(x.isInteger());  // the evaluator refuses float labels on this
  for (size_t i = 0; i < 4; ++i) {
    CHECK(label.asInt64(layout.point(i)) == static_cast<int64_t>(i + 1));
    CHECK(x.asDouble(layout.point(i)) == Approx(0.5 * static_cast<double>(i)));
    CHECK(id.asInt64(layout.point(i)) == static_cast<int64_t>(300 + i));
  }
  CHECK_FALSE(layout.field("intensity").has_value());

  // The same bytes declared big-endian: the uint16 reads byte-swapped.
  cloud.is_bigendian = true;
  const CloudLayout swapped(cloud);
  CHECK(swapped.field("id")->asInt64(swapped.point(0)) == ((300 & 0xff) << 8 | 300 >> 8));
}

TEST_CASE("a missing coordinate or truncated data is refused; fields are described",
          "[io][layout]") {
  PointCloud2Message partial = makeCloud({makeField("x", 0, PointFieldType::kFloat32),
                                          makeField("label", 4, PointFieldType::kFloat32)},
                                         8, 3);
  CHECK_THAT(thrownMessage<DecodeError>([&] { CloudLayout{partial}; }),
             Contains("no 'y' field") && Contains("fields: x, label"));
  CHECK(fieldNames(partial) == "x, label");
  CHECK(describeFields(partial) == "x:float32@0 label:float32@4");
  partial.fields[1].datatype = 9;
  CHECK(describeFields(partial) == "x:float32@0 label:unknown@4");
  CHECK(describeFields(PointCloud2Message{}) == "(no fields)");

  PointCloud2Message truncated = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32)},
      12, 3);
  REQUIRE_NOTHROW(CloudLayout{truncated});
  truncated.data.resize(10);
  CHECK_THAT(thrownMessage<DecodeError>([&] { CloudLayout{truncated}; }),
             Contains("data size 10 bytes") && Contains("row_step 36 = 36 (truncated cloud)"));
}
