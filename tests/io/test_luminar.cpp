// The real Luminar recording (shared/realdata): absolute time_sec + time_nsec per point, lz4
// chunks. Expected values come from a numpy decode of the same bag (write_reference_bags.py).
#include <catch2/catch.hpp>
#include <fstream>

#include "scan_checks.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/point_cloud_decode.hpp"
#include "thrown_message.hpp"

namespace {

using namespace stlio::io;
using stlio::io::test::thrownMessage;
using namespace stlio::io::test;

const std::string kBag = std::string(STLIO_SHARED_DIR) + "/realdata/luminar-5scans.bag";
const std::string kExpected = std::string(STLIO_TEST_DATA_DIR) + "/reference/luminar.expected";

std::vector<PointCloud2Message> readClouds() {
  REQUIRE(std::ifstream(kBag).good());
  std::vector<PointCloud2Message> clouds;
  BagHandlers h;
  h.cloud = [&](const std::string&, int64_t, const PointCloud2Message& m) { clouds.push_back(m); };
  BagReader(kBag).read({"/luminar_pointcloud"}, h);
  return clouds;
}

}  // namespace

TEST_CASE("luminar: all five scans decode to the independent decode's times and points",
          "[io][realdata]") {
  const std::vector<PointCloud2Message> clouds = readClouds();
  const ExpectedFile expected = readExpected(kExpected);
  REQUIRE(clouds.size() == 5);
  REQUIRE(expected.scans.size() == 5);
  for (size_t i = 0; i < clouds.size(); ++i) {
    DecodeStats stats;
    const stlio::Scan scan = decodePointCloud2(clouds[i], CloudDecodeOptions{}, &stats);
    CHECK(stats.time_used == TimeConvention::kSecNsecAbsolute);
    CHECK(stats.non_finite_points == expected.scans[i].non_finite);
    checkScan(scan, expected.scans[i]);
    const double sweep = scan.end_time - scan.start_time;
    CHECK(sweep > 0.05);
    CHECK(sweep < 0.15);
    // This driver stamps the header at the sweep end, and absolute conventions ignore it.
    CHECK(std::abs(scan.end_time - scan.header_stamp_ns * 1e-9) < 1e-6);
    CloudDecodeOptions at_end;
    at_end.stamp = StampPosition::kSweepEnd;
    CHECK(decodePointCloud2(clouds[i], at_end).start_time == scan.start_time);
  }
}

TEST_CASE("luminar: real nav_msgs/Odometry reads; unsupported topics are refused by name",
          "[io][realdata]") {
  BagReader reader(kBag);
  const std::vector<BagTopic> topics = reader.topics();
  REQUIRE(topics.size() == 3);
  std::vector<OdometryMessage> odometry;
  BagHandlers h;
  h.odometry = [&](const std::string&, int64_t, const OdometryMessage& m) {
    odometry.push_back(m);
  };
  reader.read({"/base_pose_ground_truth"}, h);
  REQUIRE(odometry.size() == 5);
  for (const OdometryMessage& m : odometry) {
    CHECK(m.header.stamp_ns > 0);
    CHECK(m.position.allFinite());
    CHECK(std::abs(m.orientation.norm() - 1.0) < 1e-6);
  }
  h.cloud = [](const std::string&, int64_t, const PointCloud2Message&) {};
  CHECK_THAT(thrownMessage<BagError>([&] { reader.read({}, h); }),
             Catch::Matchers::Contains("/base_scan") &&
                 Catch::Matchers::Contains("sensor_msgs/LaserScan"));
}
