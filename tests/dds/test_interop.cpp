// Wire compatibility with ROS 2, checked against an independent CDR implementation
// (@foxglove/rosmsg2-serialization with ROS 2's own nav_msgs/Odometry definition,
// tests/fixtures/ros2bag/cdr_tool.js): the bytes a plain Cyclone DDS subscriber takes off
// stliod's odometry topic decode to the published values, and the independent encoder writes
// the very same bytes.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dds_test_helpers.hpp"
#include "nav_msgs.h"
#include "ros2_bag_writer.hpp"
#include "stlio/dds/cdr.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/run/odometry_output.hpp"

namespace fs = std::filesystem;
using namespace stlio;
using stlio::test::waitUntil;

namespace {

// The CDR of one sample as a subscriber receives it: taken raw (no deserialisation).
std::vector<uint8_t> takeRawCdr(dds_entity_t reader) {
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  REQUIRE(waitUntil([&] { return dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) == 1; }));
  std::vector<uint8_t> bytes(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
  ddsi_serdata_unref(sd);
  return bytes;
}

void writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

nlohmann::json toJson(const io::OdometryMessage& m) {
  auto vec = [](const Eigen::Vector3d& v) {
    return nlohmann::json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}};
  };
  const int64_t sec = m.header.stamp_ns / 1000000000, nsec = m.header.stamp_ns % 1000000000;
  return {
      {"header", {{"stamp", {{"sec", sec}, {"nanosec", nsec}}}, {"frame_id", m.header.frame_id}}},
      {"child_frame_id", m.child_frame_id},
      {"pose",
       {{"pose",
         {{"position", vec(m.position)},
          {"orientation",
           {{"x", m.orientation.x()},
            {"y", m.orientation.y()},
            {"z", m.orientation.z()},
            {"w", m.orientation.w()}}}}},
        {"covariance", m.pose_covariance}}},
      {"twist",
       {{"twist", {{"linear", vec(m.linear_velocity)}, {"angular", vec(m.angular_velocity)}}},
        {"covariance", m.twist_covariance}}}};
}

}  // namespace

TEST_CASE("our odometry on the wire is ROS 2's nav_msgs/Odometry, byte for byte") {
  const std::string dir = std::string(STLIO_TEST_DATA_DIR) + "/interop";
  fs::create_directories(dir);
  // The daemon's odometry of a result with awkward values (negative, tiny, irrational).
  ScanResult r;
  r.time = 1700000123.456789012;
  r.has_pose = true;
  r.world_T_body.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  r.world_T_body.translation() = Eigen::Vector3d(-12.25, 3.0 / 7.0, 1e-9);
  r.velocity = {0.1, -0.2, std::sqrt(2.0)};
  r.angular_velocity = {-0.003, 0.5, M_PI};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) r.pose_cov(i, j) = 1e-4 * (i + 1) + 1e-6 * j;
  const io::OdometryMessage sent = run::toOdometry(r, run::OutputConfig{});

  dds::Participant participant(20);
  // A plain Cyclone subscriber on the generated nav_msgs type, taking serialised samples.
  const dds_entity_t topic =
      dds_create_topic(participant.handle(), &nav_msgs_msg_dds__Odometry__desc, "rt/stlio/odometry",
                       nullptr, nullptr);
  REQUIRE(topic > 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t reader = dds_create_reader(participant.handle(), topic, qos, nullptr);
  dds_delete_qos(qos);
  REQUIRE(reader > 0);
  dds::Writer<io::OdometryMessage> writer(participant, "rt/stlio/odometry", dds::reliableQos());
  REQUIRE(waitUntil([&] { return writer.matchedReaders() == 1; }));
  writer.write(sent);
  const std::vector<uint8_t> wire = takeRawCdr(reader);
  REQUIRE(wire.size() > 4);
  CHECK(wire[0] == 0);
  CHECK(wire[1] == 1);  // CDR little-endian: what ROS 2 speaks
  writeFile(dir + "/ours.cdr", wire);

  // The independent decoder reads our bytes as the values we sent.
  const auto decoded =
      test::runRos2Tool("cdr_tool.js", {"decode", "nav_msgs/msg/Odometry", dir + "/ours.cdr"}, dir);
  INFO(decoded.err);
  REQUIRE(decoded.exit_code == 0);
  const nlohmann::json got = nlohmann::json::parse(decoded.out);
  const nlohmann::json want = toJson(sent);
  CHECK(got == want);

  // The independent encoder writes the very same bytes for those values.
  std::ofstream(dir + "/values.json") << want.dump();
  const auto encoded = test::runRos2Tool(
      "cdr_tool.js", {"encode", "nav_msgs/msg/Odometry", dir + "/values.json", dir + "/theirs.cdr"},
      dir);
  INFO(encoded.err);
  REQUIRE(encoded.exit_code == 0);
  const std::vector<uint8_t> theirs = readFile(dir + "/theirs.cdr");
  CHECK(theirs == wire);
  CHECK(dds::encodeCdr(sent) == wire);  // what stlio-record --mcap stores
  // And our decoder reads theirs back exactly.
  const io::OdometryMessage back =
      dds::decodeCdr<io::OdometryMessage>(theirs.data(), theirs.size());
  CHECK(back.header.stamp_ns == sent.header.stamp_ns);
  CHECK(back.position == sent.position);
  CHECK(back.orientation.coeffs() == sent.orientation.coeffs());
  CHECK(back.pose_covariance == sent.pose_covariance);
  CHECK(back.linear_velocity == sent.linear_velocity);
  CHECK(back.angular_velocity == sent.angular_velocity);
  dds_delete(reader);
  dds_delete(topic);
}
