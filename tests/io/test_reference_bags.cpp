// Bags written by the reference implementation (python3-rosbag, tests/io/write_reference_bags.py)
// in every supported time convention and compression, read with BagReader and decoded.
#include <catch2/catch.hpp>

#include "scan_checks.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/point_cloud_decode.hpp"

namespace {

using namespace stlio::io;
using namespace stlio::io::test;

const std::string kReferenceDir = std::string(STLIO_TEST_DATA_DIR) + "/reference/";

ManifestCase findCase(const std::string& name) {
  for (const ManifestCase& c : readManifest(kReferenceDir + "manifest.txt")) {
    if (c.name == name) return c;
  }
  FAIL("case " << name << " missing from the manifest");
  return {};
}

struct ReadBag {
  std::vector<BagTopic> topics;
  std::vector<int64_t> receive_ns;
  std::vector<PointCloud2Message> clouds;
  std::vector<LivoxCustomMessage> livox;
  std::vector<ImuMessage> imus;
};

ReadBag readBag(const std::string& path, const std::string& topic) {
  BagReader reader(path);
  ReadBag out;
  out.topics = reader.topics();
  BagHandlers h;
  h.cloud = [&](const std::string&, int64_t t, const PointCloud2Message& m) {
    out.receive_ns.push_back(t);
    out.clouds.push_back(m);
  };
  h.livox = [&](const std::string&, int64_t t, const LivoxCustomMessage& m) {
    out.receive_ns.push_back(t);
    out.livox.push_back(m);
  };
  h.imu = [&](const std::string&, int64_t t, const ImuMessage& m) {
    out.receive_ns.push_back(t);
    out.imus.push_back(m);
  };
  reader.read({topic}, h);
  return out;
}

void checkTopics(const ReadBag& bag, const ManifestCase& c, const std::string& datatype,
                 size_t count) {
  REQUIRE(bag.topics.size() == 1);
  CHECK(bag.topics[0].name == c.topic);
  CHECK(bag.topics[0].datatype == datatype);
  CHECK(bag.topics[0].message_count == count);
}

// Decodes every message of the case's three bags and compares with the script's values.
void checkCloudCase(const std::string& name) {
  const ManifestCase c = findCase(name);
  const ExpectedFile expected = readExpected(kReferenceDir + name + ".expected");
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string path = kReferenceDir + name + "_" + compression + ".bag";
    INFO(path);
    const ReadBag bag = readBag(path, c.topic);
    const bool livox = c.kind == "livox";
    const std::string datatype = name == "livox_custom_v1"   ? "livox_ros_driver/CustomMsg"
                                 : name == "livox_custom_v2" ? "livox_ros_driver2/CustomMsg"
                                                             : "sensor_msgs/PointCloud2";
    checkTopics(bag, c, datatype, expected.scans.size());
    REQUIRE((livox ? bag.livox.size() : bag.clouds.size()) == expected.scans.size());
    CloudDecodeOptions options;  // kAuto: detection must find the case's convention
    options.stamp = c.stamp == "end" ? StampPosition::kSweepEnd : StampPosition::kSweepStart;
    for (size_t m = 0; m < expected.scans.size(); ++m) {
      DecodeStats stats;
      const stlio::Scan scan = livox ? decodeLivoxCustom(bag.livox[m], &stats)
                                     : decodePointCloud2(bag.clouds[m], options, &stats);
      CHECK(stats.time_used == parseTimeConvention(c.convention));
      CHECK(stats.non_finite_points == expected.scans[m].non_finite);
      CHECK(bag.receive_ns[m] == expected.scans[m].stamp_ns + 1000000);
      checkScan(scan, expected.scans[m]);
    }
  }
}

}  // namespace

TEST_CASE("reference bags: Velodyne float32 time, stamp at sweep start", "[io][reference]") {
  checkCloudCase("velodyne");
  // With the stamp at sweep start and the first point at time 0, a point's relative time is the
  // float32 value itself, bit for bit.
  const ReadBag bag = readBag(kReferenceDir + "velodyne_none.bag", "/velodyne_points");
  const stlio::Scan scan = decodePointCloud2(bag.clouds[0], CloudDecodeOptions{});
  const uint32_t time_offset = 18;
  for (const stlio::ScanPoint& p : scan.points) {
    float raw = 0.f;
    std::memcpy(&raw, &bag.clouds[0].data[p.index * 22 + time_offset], 4);
    REQUIRE(p.time == static_cast<double>(raw));
  }
}

TEST_CASE("reference bags: Velodyne float32 time, stamp at sweep end", "[io][reference]") {
  checkCloudCase("velodyne_end");
}

TEST_CASE("reference bags: Ouster organised, uint32 t, NaN returns, padding", "[io][reference]") {
  checkCloudCase("ouster");
}

TEST_CASE("reference bags: Livox PointCloud2 with offset_time", "[io][reference]") {
  checkCloudCase("livox_offset");
}

TEST_CASE("reference bags: Livox PointCloud2 with absolute float64 timestamp", "[io][reference]") {
  checkCloudCase("livox_timestamp");
}

TEST_CASE("reference bags: timestamp in nanoseconds", "[io][reference]") {
  checkCloudCase("timestamp_ns");
}

TEST_CASE("reference bags: livox_ros_driver/CustomMsg", "[io][reference]") {
  checkCloudCase("livox_custom_v1");
}

TEST_CASE("reference bags: livox_ros_driver2/CustomMsg", "[io][reference]") {
  checkCloudCase("livox_custom_v2");
}

TEST_CASE("reference bags: sensor_msgs/Imu", "[io][reference]") {
  const ManifestCase c = findCase("imu");
  const ExpectedFile expected = readExpected(kReferenceDir + "imu.expected");
  REQUIRE(expected.imus.size() == 5);
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string path = kReferenceDir + "imu_" + compression + ".bag";
    INFO(path);
    const ReadBag bag = readBag(path, c.topic);
    checkTopics(bag, c, "sensor_msgs/Imu", 5);
    REQUIRE(bag.imus.size() == 5);
    for (size_t i = 0; i < 5; ++i) {
      const ImuMessage& m = bag.imus[i];
      const ExpectedImu& e = expected.imus[i];
      CHECK(m.header.stamp_ns == e.stamp_ns);
      CHECK(m.header.frame_id == e.frame);
      const std::vector<double> got = {
          m.orientation.w(),           m.orientation.x(),
          m.orientation.y(),           m.orientation.z(),
          m.angular_velocity.x(),      m.angular_velocity.y(),
          m.angular_velocity.z(),      m.linear_acceleration.x(),
          m.linear_acceleration.y(),   m.linear_acceleration.z(),
          m.orientation_covariance[0], m.linear_acceleration_covariance[8]};
      CHECK(got == e.values);
    }
  }
}
