// Decoder semantics on small hand-built clouds: stamp position, azimuth reconstruction, byte
// order, non-finite values, field fallbacks, numeric types.
#include <catch2/catch.hpp>
#include <cmath>

#include "stlio/io/cloud_build.hpp"
#include "stlio/io/point_cloud_decode.hpp"

namespace {

using namespace stlio::io;
constexpr double kPi = 3.14159265358979323846;
constexpr int64_t kStamp = 1700000000'000000000;

// Ouster-like: x y z f32, t u32 @12, point_step 16.
PointCloud2Message tCloud(const std::vector<uint32_t>& t_ns) {
  PointCloud2Message c = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32), makeField("t", 12, PointFieldType::kUInt32)},
      16, static_cast<uint32_t>(t_ns.size()));
  c.header.stamp_ns = kStamp;
  for (size_t i = 0; i < t_ns.size(); ++i) {
    setField(c, i, 0, 1.0f);
    setField(c, i, 12, t_ns[i]);
  }
  return c;
}

}  // namespace

TEST_CASE("stamp at sweep start or end places the sweep", "[io][decode]") {
  const PointCloud2Message c = tCloud({500, 20'000'000, 100'000'000, 0});
  CloudDecodeOptions options;
  const stlio::Scan start = decodePointCloud2(c, options);
  CHECK(start.start_time == Approx(1.7e9).epsilon(0).margin(1e-6));
  CHECK(start.end_time - start.start_time == Approx(0.1).margin(1e-12));
  CHECK(start.points[0].time == Approx(500e-9).margin(1e-15));
  CHECK(start.points[3].time == 0.0);

  options.stamp = StampPosition::kSweepEnd;
  const stlio::Scan end = decodePointCloud2(c, options);
  CHECK(std::abs(end.end_time - 1.7e9) < 1e-6);  // the latest point lands on the stamp
  CHECK(std::abs(end.start_time - (1.7e9 - 0.1)) < 1e-6);
  for (size_t i = 0; i < 4; ++i) CHECK(end.points[i].time == start.points[i].time);
}

TEST_CASE("azimuth reconstruction follows the rotation, per ring", "[io][decode]") {
  // Two rings firing alternately, 8 azimuth steps of a clockwise sweep over 7/8 of a turn.
  PointCloud2Message c = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32), makeField("ring", 12, PointFieldType::kUInt16)},
      14, 16);
  c.header.stamp_ns = kStamp;
  for (uint32_t i = 0; i < 16; ++i) {
    const double azimuth = 0.3 - 2.0 * kPi * (i / 2) / 8.0 - (i % 2) * 0.01;  // ring 1 lags
    setField(c, i, 0, static_cast<float>(10 * std::cos(azimuth)));
    setField(c, i, 4, static_cast<float>(10 * std::sin(azimuth)));
    setField(c, i, 12, static_cast<uint16_t>(i % 2));
  }
  CHECK_THROWS_AS(decodePointCloud2(c, CloudDecodeOptions{}), DecodeError);
  CloudDecodeOptions options;
  options.allow_azimuth_time = true;
  options.sweep_period = 0.1;
  DecodeStats stats;
  const stlio::Scan scan = decodePointCloud2(c, options, &stats);
  CHECK(stats.time_used == TimeConvention::kAzimuth);
  REQUIRE(scan.points.size() == 16);
  for (uint32_t i = 0; i < 16; ++i) {
    const double expected = ((i / 2) / 8.0 + (i % 2) * 0.01 / (2 * kPi)) * 0.1;
    CHECK(scan.points[i].time == Approx(expected).margin(1e-6));
  }
  CHECK(scan.start_time == Approx(1.7e9).epsilon(0).margin(1e-6));

  // Configured the wrong way round, each step reads as 1/8 turn backwards: the order reverses.
  options.clockwise = false;
  const stlio::Scan ccw = decodePointCloud2(c, options);
  CHECK(ccw.points[2].time > ccw.points[14].time);
}

TEST_CASE("big-endian clouds are honoured", "[io][decode]") {
  PointCloud2Message little = tCloud({0, 1000});
  setField(little, 1, 4, -2.5f);
  PointCloud2Message big = little;
  big.is_bigendian = true;
  for (size_t p = 0; p < 2; ++p) {
    for (size_t f = 0; f < 4; ++f) {
      auto* b = &big.data[p * 16 + f * 4];
      std::reverse(b, b + 4);
    }
  }
  const stlio::Scan a = decodePointCloud2(little, CloudDecodeOptions{});
  const stlio::Scan b = decodePointCloud2(big, CloudDecodeOptions{});
  REQUIRE(b.points.size() == 2);
  CHECK(b.points[1].y == -2.5f);
  CHECK(b.points[1].time == a.points[1].time);
}

TEST_CASE("non-finite points are counted, not kept, indices stay input positions", "[io][decode]") {
  PointCloud2Message c = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat64), makeField("y", 8, PointFieldType::kFloat64),
       makeField("z", 16, PointFieldType::kFloat64),
       makeField("reflectivity", 24, PointFieldType::kUInt8),
       makeField("laser_id", 25, PointFieldType::kUInt8),
       makeField("time", 26, PointFieldType::kFloat64)},
      40, 3, 2);  // organised 2 x 3, 6 bytes padding per point
  for (uint32_t i = 0; i < 6; ++i) {
    setField(c, i, 0, 0.5 * i);
    setField(c, i, 24, static_cast<uint8_t>(10 + i));
    setField(c, i, 25, static_cast<uint8_t>(i));
    setField(c, i, 26, 0.001 * i);
  }
  setField(c, 1, 8, std::numeric_limits<double>::quiet_NaN());
  setField(c, 4, 16, std::numeric_limits<double>::infinity());
  setField(c, 5, 26, std::numeric_limits<double>::quiet_NaN());  // finite point, NaN time
  DecodeStats stats;
  const stlio::Scan scan = decodePointCloud2(c, CloudDecodeOptions{}, &stats);
  CHECK(scan.input_point_count == 6);
  CHECK(stats.non_finite_points == 3);
  REQUIRE(scan.points.size() == 3);
  CHECK(scan.points[0].index == 0);
  CHECK(scan.points[1].index == 2);
  CHECK(scan.points[2].index == 3);
  CHECK(scan.points[2].x == 1.5f);
  CHECK(scan.points[2].intensity == 13.f);  // reflectivity when there is no intensity
  CHECK(scan.points[2].ring == 3);          // laser_id as ring
  CHECK(scan.points[2].time == Approx(0.003).margin(1e-12));
}

TEST_CASE("empty clouds decode to empty scans at the header stamp", "[io][decode]") {
  PointCloud2Message c = tCloud({});
  DecodeStats stats;
  const stlio::Scan scan = decodePointCloud2(c, CloudDecodeOptions{}, &stats);
  CHECK(scan.points.empty());
  CHECK(scan.input_point_count == 0);
  CHECK(scan.start_time == scan.end_time);
  CHECK(std::abs(scan.start_time - 1.7e9) < 1e-6);

  LivoxCustomMessage livox;
  livox.header.stamp_ns = kStamp;
  const stlio::Scan empty = decodeLivoxCustom(livox);
  CHECK(empty.points.empty());
  CHECK(std::abs(empty.start_time - 1.7e9) < 1e-6);
}

TEST_CASE("cloud_build writes exact driver layouts", "[io][decode]") {
  // Ouster OS1 layout from the driver, with the decoder reading it back.
  PointCloud2Message c = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32),
       makeField("intensity", 16, PointFieldType::kFloat32),
       makeField("t", 20, PointFieldType::kUInt32),
       makeField("reflectivity", 24, PointFieldType::kUInt16),
       makeField("ring", 26, PointFieldType::kUInt16),
       makeField("ambient", 28, PointFieldType::kUInt16),
       makeField("range", 32, PointFieldType::kUInt32)},
      48, 4, 2);
  CHECK(c.row_step == 192);
  CHECK(c.data.size() == 384);
  setField(c, 5, fieldOffset(c, "ring"), uint16_t{1});
  setField(c, 5, fieldOffset(c, "t"), uint32_t{123456});
  setField(c, 5, fieldOffset(c, "intensity"), 7.5f);
  CHECK(c.data[192 + 48 + 26] == 1);  // row 1, col 1, little-endian
  CHECK(getField<uint32_t>(c, 5, 20) == 123456u);
  CHECK_THROWS_AS(setField(c, 8, 0, 1.0f), std::out_of_range);
  CHECK_THROWS_AS(fieldOffset(c, "time"), std::out_of_range);
  const stlio::Scan scan = decodePointCloud2(c, CloudDecodeOptions{});
  REQUIRE(scan.points.size() == 8);
  CHECK(scan.points[5].ring == 1);
  CHECK(scan.points[5].intensity == 7.5f);
  CHECK(scan.points[5].time == Approx(123456e-9).margin(1e-15));
}
