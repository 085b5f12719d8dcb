// Every topic type written and read back over loopback DDS: the conversions between the plain
// structs and the generated C types lose nothing.
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

#include "dds_test_helpers.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/stlio_messages.hpp"

using namespace stlio;
using stlio::test::waitUntil;

namespace {

template <class Message>
Message roundTrip(uint32_t domain, const Message& sent, const dds::TopicQos& qos = {}) {
  dds::Participant participant(domain);
  dds::Reader<Message> reader(participant, "rt/test_topic", qos);
  dds::Writer<Message> writer(participant, "rt/test_topic", qos);
  REQUIRE(waitUntil([&] { return writer.matchedReaders() == 1; }));
  writer.write(sent);
  REQUIRE(reader.waitForData(5000));
  std::vector<Message> got = reader.take();
  REQUIRE(got.size() == 1);
  return got.front();
}

io::Header header(int64_t stamp_ns, const std::string& frame) {
  io::Header h;
  h.stamp_ns = stamp_ns;
  h.frame_id = frame;
  return h;
}

}  // namespace

TEST_CASE("CTest points DDS at the loopback config") {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  REQUIRE(uri != nullptr);
  CHECK(std::string(uri).find("cyclonedds-loopback.xml") != std::string::npos);
}

TEST_CASE("sensor_msgs/Imu round trip") {
  io::ImuMessage m;
  m.header = header(1700000000123456789, "imu_link");
  m.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  m.angular_velocity = {0.1, -0.2, 0.3};
  m.linear_acceleration = {0.4, 9.8, -1.5};
  for (int i = 0; i < 9; ++i) {
    m.orientation_covariance[i] = i;
    m.angular_velocity_covariance[i] = 10 + i;
    m.linear_acceleration_covariance[i] = 20 + i;
  }
  const io::ImuMessage got = roundTrip(10, m);
  CHECK(got.header.stamp_ns == m.header.stamp_ns);
  CHECK(got.header.frame_id == "imu_link");
  CHECK(got.orientation.coeffs() == m.orientation.coeffs());
  CHECK(got.angular_velocity == m.angular_velocity);
  CHECK(got.linear_acceleration == m.linear_acceleration);
  CHECK(got.orientation_covariance == m.orientation_covariance);
  CHECK(got.angular_velocity_covariance == m.angular_velocity_covariance);
  CHECK(got.linear_acceleration_covariance == m.linear_acceleration_covariance);
}

TEST_CASE("sensor_msgs/PointCloud2 round trip, also a stamp before 1970") {
  io::PointCloud2Message m;
  m.header = header(-1500000000, "velodyne");  // -1.5 s: sec -2, nanosec 5e8 on the wire
  m.height = 2;
  m.width = 3;
  m.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"ring", 12, 4, 1}};
  m.point_step = 16;
  m.row_step = 48;
  m.is_bigendian = false;
  m.is_dense = true;
  for (int i = 0; i < 96; ++i) m.data.push_back(static_cast<uint8_t>(i * 7));
  const io::PointCloud2Message got = roundTrip(11, m, dds::sensorDataQos());
  CHECK(got.header.stamp_ns == m.header.stamp_ns);
  CHECK(got.height == 2);
  CHECK(got.width == 3);
  REQUIRE(got.fields.size() == 4);
  CHECK(got.fields[3].name == "ring");
  CHECK(got.fields[3].offset == 12);
  CHECK(got.fields[3].datatype == 4);
  CHECK(got.point_step == 16);
  CHECK(got.row_step == 48);
  CHECK(got.is_dense);
  CHECK(got.data == m.data);
}

TEST_CASE("nav_msgs/Odometry round trip") {
  io::OdometryMessage m;
  m.header = header(42000000001, "odom");
  m.child_frame_id = "base_link";
  m.position = {1, 2, 3};
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  m.linear_velocity = {0.5, 0, -0.1};
  m.angular_velocity = {0, 0.2, 0};
  for (int i = 0; i < 36; ++i) {
    m.pose_covariance[i] = 1e-3 * i;
    m.twist_covariance[i] = -1.0 * i;
  }
  const io::OdometryMessage got = roundTrip(12, m);
  CHECK(got.header.stamp_ns == m.header.stamp_ns);
  CHECK(got.child_frame_id == "base_link");
  CHECK(got.position == m.position);
  CHECK(got.orientation.coeffs() == m.orientation.coeffs());
  CHECK(got.linear_velocity == m.linear_velocity);
  CHECK(got.angular_velocity == m.angular_velocity);
  CHECK(got.pose_covariance == m.pose_covariance);
  CHECK(got.twist_covariance == m.twist_covariance);
}

TEST_CASE("stlio labels, map delta, snapshot and status round trip") {
  dds::ScanLabelsMessage labels;
  labels.header = header(5000000000, "lidar");
  labels.scan_index = 17;
  labels.state = dds::TrackingState::kDegraded;
  labels.has_pose = true;
  labels.labels = {0, 1, 2, 3, 0};
  labels.facts.pose_time = 5.0999;
  labels.facts.mapping_ms = 2.5;
  labels.facts.map_points = 123456789012;
  labels.facts.grown_points = 7;
  labels.facts.long_term_points = 11;
  labels.facts.message = "hello";
  const dds::ScanLabelsMessage l = roundTrip(13, labels);
  CHECK(l.scan_index == 17);
  CHECK(l.state == dds::TrackingState::kDegraded);
  CHECK(l.has_pose);
  CHECK(l.labels == labels.labels);
  CHECK(l.facts.pose_time == labels.facts.pose_time);
  CHECK(l.facts.mapping_ms == 2.5);
  CHECK(l.facts.long_term_points == 11);
  CHECK(l.facts.map_points == 123456789012);
  CHECK(l.facts.grown_points == 7);
  CHECK(l.facts.message == "hello");

  dds::MapDeltaMessage delta;
  delta.header = header(6000000000, "odom");
  delta.delta.version = 9;
  delta.delta.resolution = 0.05;
  delta.delta.removal_voxel = 0.2;
  delta.delta.removed = {{1, -2, 3}, {-4, 5, -6}};
  delta.delta.added = {{0.1f, 0.2f, 0.3f}, {-1.f, 2.f, -3.f}};
  const dds::MapDeltaMessage d = roundTrip(14, delta);
  CHECK(d.delta.version == 9);
  CHECK(d.delta.resolution == 0.05);
  CHECK(d.delta.removal_voxel == 0.2);
  REQUIRE(d.delta.removed.size() == 2);
  CHECK(d.delta.removed[1] == RegionKey{-4, 5, -6});
  CHECK(d.delta.added == delta.delta.added);

  dds::MapSnapshotMessage snap;
  snap.header = header(7000000000, "odom");
  snap.snapshot.version = 10;
  snap.snapshot.resolution = 0.05;
  snap.snapshot.removal_voxel = 0.1;
  snap.snapshot.points = {{1.f, 2.f, 3.f}};
  const dds::MapSnapshotMessage s = roundTrip(15, snap, dds::latchedQos());
  CHECK(s.snapshot.version == 10);
  CHECK(s.snapshot.removal_voxel == 0.1);
  CHECK(s.snapshot.points == snap.snapshot.points);

  dds::StatusMessage status;
  status.header = header(8000000000, "");
  status.state = "tracking";
  status.message = "all well";
  status.uptime_s = 12.5;
  status.scans_dropped = 3;
  status.latency = {{"end_to_end", 1.5, 9.5, 12.0}};
  status.queues = {{"imu", 4, 8192}};
  status.map_points = 99;
  status.input_issues = {{"imu_gap", 2}};
  status.memory = {{"process_rss", 123456789012ull}, {"static_map", 42}};
  const dds::StatusMessage st = roundTrip(16, status);
  CHECK(st.state == "tracking");
  CHECK(st.message == "all well");
  CHECK(st.uptime_s == 12.5);
  CHECK(st.scans_dropped == 3);
  REQUIRE(st.latency.size() == 1);
  CHECK(st.latency[0].stage == "end_to_end");
  CHECK(st.latency[0].p99_ms == 9.5);
  REQUIRE(st.queues.size() == 1);
  CHECK(st.queues[0].capacity == 8192);
  CHECK(st.map_points == 99);
  REQUIRE(st.input_issues.size() == 1);
  CHECK(st.input_issues[0].issue == "imu_gap");
  CHECK(st.input_issues[0].count == 2);
  REQUIRE(st.memory.size() == 2);
  CHECK(st.memory[0].component == "process_rss");
  CHECK(st.memory[0].bytes == 123456789012ull);
  CHECK(st.memory[1].component == "static_map");
  CHECK(st.memory[1].bytes == 42);
}

TEST_CASE("a listener reader hands every sample to its callback in order") {
  dds::Participant participant(17);
  std::vector<int64_t> stamps;
  std::atomic<int> count{0};
  dds::Reader<io::ImuMessage> reader(participant, "rt/imu", dds::reliableQos(100),
                                     [&](io::ImuMessage&& m) {
                                       stamps.push_back(m.header.stamp_ns);
                                       ++count;
                                     });
  dds::Writer<io::ImuMessage> writer(participant, "rt/imu", dds::reliableQos(100));
  REQUIRE(waitUntil([&] { return writer.matchedReaders() == 1; }));
  io::ImuMessage m;
  for (int i = 0; i < 50; ++i) {
    m.header.stamp_ns = 1000 + i;
    writer.write(m);
  }
  REQUIRE(waitUntil([&] { return count.load() == 50; }));
  for (int i = 0; i < 50; ++i) CHECK(stamps[i] == 1000 + i);
}

TEST_CASE("a bad domain id is a clear error") {
  CHECK_THROWS_WITH(dds::Participant(100000), Catch::Contains("cannot join DDS domain 100000"));
}

TEST_CASE("Livox CustomMsg round trip under both ROS 2 names") {
  io::LivoxCustomMessage m;
  m.header = header(1600000000500000000, "livox_frame");
  m.timebase = 1600000000400000000ull;
  m.point_num = 2;
  m.lidar_id = 3;
  m.rsvd = {7, 8, 9};
  m.points = {{100, 1.f, 2.f, 3.f, 40, 0x10, 2}, {200, -1.f, -2.f, -3.f, 41, 0x20, 3}};
  auto check = [&](const io::LivoxCustomMessage& got) {
    CHECK(got.header.stamp_ns == m.header.stamp_ns);
    CHECK(got.header.frame_id == "livox_frame");
    CHECK(got.timebase == m.timebase);
    CHECK(got.point_num == 2);
    CHECK(got.lidar_id == 3);
    CHECK(got.rsvd == m.rsvd);
    REQUIRE(got.points.size() == 2);
    CHECK(got.points[1].offset_time == 200);
    CHECK(got.points[1].z == -3.f);
    CHECK(got.points[1].reflectivity == 41);
    CHECK(got.points[1].tag == 0x20);
    CHECK(got.points[1].line == 3);
  };
  dds::LivoxDriver2Message a;
  static_cast<io::LivoxCustomMessage&>(a) = m;
  check(roundTrip(18, a, dds::sensorDataQos()));
  dds::LivoxInterfacesMessage b;
  static_cast<io::LivoxCustomMessage&>(b) = m;
  check(roundTrip(19, b));
}
