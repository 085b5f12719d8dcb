// Malformed PointCloud2 messages: a DecodeError that names the problem, never a crash.
#include <catch2/catch.hpp>

#include "stlio/io/cloud_build.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "thrown_message.hpp"

namespace {

using namespace stlio::io;
using Catch::Matchers::Contains;
using stlio::io::test::thrownMessage;

// Velodyne layout, 4 points.
PointCloud2Message velodyne() {
  PointCloud2Message c = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32),
       makeField("intensity", 12, PointFieldType::kFloat32),
       makeField("ring", 16, PointFieldType::kUInt16),
       makeField("time", 18, PointFieldType::kFloat32)},
      22, 4);
  for (size_t i = 0; i < 4; ++i) {
    setField(c, i, 0, 1.0f + i);
    setField(c, i, 18, 0.01f * i);
  }
  return c;
}

void expectError(const PointCloud2Message& cloud, const std::string& a, const std::string& b) {
  CHECK_THAT(thrownMessage<DecodeError>([&] { decodePointCloud2(cloud, CloudDecodeOptions{}); }),
             Contains(a) && Contains(b));
}

}  // namespace

TEST_CASE("malformed clouds raise DecodeError naming the problem", "[io][decode]") {
  REQUIRE_NOTHROW(decodePointCloud2(velodyne(), CloudDecodeOptions{}));

  SECTION("truncated data") {
    PointCloud2Message c = velodyne();
    c.data.resize(c.data.size() - 5);
    expectError(c, "data size 83 bytes", "height 1 x row_step 88 = 88 (truncated");
  }
  SECTION("extra data") {
    PointCloud2Message c = velodyne();
    c.data.resize(c.data.size() + 3);
    expectError(c, "data size 91", "extra bytes");
  }
  SECTION("row_step smaller than width x point_step") {
    PointCloud2Message c = velodyne();
    c.row_step = 80;
    expectError(c, "row_step 80", "width 4 x point_step 22 = 88");
  }
  SECTION("point_step smaller than the fields") {
    PointCloud2Message c = velodyne();
    c.point_step = 16;
    expectError(c, "point_step 16 is smaller than the end of field 'ring'", "at byte 18");
  }
  SECTION("missing x") {
    PointCloud2Message c = velodyne();
    c.fields[0].name = "u";
    expectError(c, "no 'x' field", "fields: u, y, z, intensity, ring, time");
  }
  SECTION("missing z") {
    PointCloud2Message c = velodyne();
    c.fields[2].name = "w";
    expectError(c, "no 'z' field", "fields: x, y, w");
  }
  SECTION("unknown datatype") {
    PointCloud2Message c = velodyne();
    c.fields[3].datatype = 9;
    expectError(c, "field 'intensity' has unknown datatype code 9", "1..8");
  }
  SECTION("overlapping fields") {
    PointCloud2Message c = velodyne();
    c.fields[1].offset = 2;
    expectError(c, "fields 'x'", "and 'y' (offset 2, float32 x1) overlap");
  }
  SECTION("count 0") {
    PointCloud2Message c = velodyne();
    c.fields[4].count = 0;
    expectError(c, "field 'ring'", "has count 0");
  }
  SECTION("duplicate field") {
    PointCloud2Message c = velodyne();
    c.fields[3].name = "ring";
    expectError(c, "field 'ring' appears twice", "fields: x, y, z, ring, ring, time");
  }
  SECTION("no time field") {
    PointCloud2Message c = velodyne();
    c.fields.pop_back();
    expectError(c, "no per-point time field (fields: x, y, z, intensity, ring)",
                "enable azimuth reconstruction");
  }
  SECTION("configured convention whose field is absent") {
    CloudDecodeOptions options;
    options.time = TimeConvention::kTNanoseconds;
    CHECK_THAT(thrownMessage<DecodeError>([&] { decodePointCloud2(velodyne(), options); }),
               Contains("needs field 't'") && Contains("fields: x, y, z, intensity"));
  }
  SECTION("no fields at all") {
    PointCloud2Message c = velodyne();
    c.fields.clear();
    expectError(c, "no 'x' field", "fields: none");
  }
}

TEST_CASE("time convention names parse and print", "[io][decode]") {
  for (const char* name :
       {"auto", "time", "t", "offset_time", "timestamp", "time_sec_nsec", "azimuth"}) {
    CHECK(std::string(toString(parseTimeConvention(name))) == name);
  }
  CHECK(parseTimeConvention("OFFSET_TIME") == TimeConvention::kOffsetTime);
  CHECK_THAT(thrownMessage<std::invalid_argument>([&] { parseTimeConvention("stamp"); }),
             Contains("'stamp'") && Contains("offset_time"));
}

TEST_CASE("point times out of range are dropped, a cloud spanning more than a sweep refused",
          "[io][decode]") {
  // Found by fuzz_pointcloud2: absolute times far apart overflowed the ns arithmetic.
  SECTION("absolute timestamps before the epoch or beyond 2^62 ns: those points are dropped") {
    PointCloud2Message c = makeCloud(
        {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
         makeField("z", 8, PointFieldType::kFloat32),
         makeField("timestamp", 12, PointFieldType::kFloat64)},
        20, 4);
    const double stamps[4] = {1.7e18, 1.7e18 + 1e6, -9e18, 9.2e18};  // ns
    for (size_t i = 0; i < 4; ++i) {
      setField(c, i, 0, 1.0f + i);
      setField(c, i, 12, stamps[i]);
    }
    DecodeStats stats;
    const stlio::Scan scan = decodePointCloud2(c, CloudDecodeOptions{}, &stats);
    CHECK(scan.points.size() == 2);
    CHECK(stats.non_finite_points == 2);
    CHECK(scan.end_time - scan.start_time == Approx(1e-3).margin(1e-6));  // epoch s in double
  }
  SECTION("a relative time of hours: the point is dropped") {
    PointCloud2Message c = velodyne();
    setField(c, 3, 18, 5000.0f);  // s after the sweep start
    DecodeStats stats;
    CHECK(decodePointCloud2(c, CloudDecodeOptions{}, &stats).points.size() == 3);
    CHECK(stats.non_finite_points == 1);
  }
  SECTION("times spanning 20 s are not one sweep") {
    PointCloud2Message c = velodyne();
    setField(c, 3, 18, 20.0f);
    expectError(c, "point times span 20", "check input.time_convention");
  }
}
