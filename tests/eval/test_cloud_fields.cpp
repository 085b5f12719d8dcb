// Named-field access on PointCloud2 through the field list.
#include <catch2/catch.hpp>

#include "stlio/eval/cloud_fields.hpp"
#include "stlio/io/cloud_build.hpp"

using stlio::io::PointFieldType;

TEST_CASE("fields are read through offsets, padded rows and either byte order") {
  // 2 x 2 organised cloud, label first, x after padding, 4 padding bytes per row.
  auto cloud = stlio::io::makeCloud({stlio::io::makeField("label", 0, PointFieldType::kUInt8),
                                     stlio::io::makeField("x", 4, PointFieldType::kFloat32),
                                     stlio::io::makeField("id", 8, PointFieldType::kUInt16)},
                                    12, 2, 2, 4);
  for (size_t i = 0; i < 4; ++i) {
    stlio::io::setField(cloud, i, 0, static_cast<uint8_t>(i + 1));
    stlio::io::setField(cloud, i, 4, 0.5f * static_cast<float>(i));
    stlio::io::setField(cloud, i, 8, static_cast<uint16_t>(300 + i));
  }
  CHECK(stlio::eval::cloudPointCount(cloud) == 4);
  const stlio::eval::CloudField label = stlio::eval::integerField(cloud, "label", "cloud");
  const stlio::eval::CloudField x(cloud, "x", "cloud");
  const stlio::eval::CloudField id = stlio::eval::integerField(cloud, "id", "cloud");
  for (size_t i = 0; i < 4; ++i) {
    CHECK(label.asInteger(i) == static_cast<int64_t>(i + 1));
    CHECK(x.asDouble(i) == Approx(0.5 * static_cast<double>(i)));
    CHECK(id.asInteger(i) == static_cast<int64_t>(300 + i));
  }
  // The same bytes declared big-endian: the uint16 reads byte-swapped.
  cloud.is_bigendian = true;
  const stlio::eval::CloudField swapped(cloud, "id", "cloud");
  CHECK(swapped.asInteger(0) == ((300 & 0xff) << 8 | 300 >> 8));
}

TEST_CASE("missing or unusable fields are errors that list the fields found") {
  auto cloud = stlio::io::makeCloud({stlio::io::makeField("x", 0, PointFieldType::kFloat32),
                                     stlio::io::makeField("label", 4, PointFieldType::kFloat32)},
                                    8, 3);
  CHECK_THROWS_WITH(stlio::eval::CloudField(cloud, "y", "scan 7"),
                    Catch::Contains("scan 7") && Catch::Contains("no field `y`") &&
                        Catch::Contains("x:float32@0 label:float32@4"));
  CHECK_THROWS_WITH(stlio::eval::integerField(cloud, "label", "scan 7"),
                    Catch::Contains("must be an integer type"));
  cloud.data.resize(10);
  CHECK_THROWS_WITH(stlio::eval::CloudField(cloud, "x", "scan 7"),
                    Catch::Contains("10 data bytes"));
}
