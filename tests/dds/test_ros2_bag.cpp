// ROS 2 bags written by an independent implementation (tests/fixtures/ros2bag: @mcap/core with
// zstd / lz4 / no compression, better-sqlite3 for .db3, CDR by @foxglove/rosmsg2-serialization)
// from a simulated ROS 1 bag read back message for message as that bag.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>

#include "../run/run_test_data.hpp"
#include "ros2_bag_writer.hpp"
#include "stlio/dds/cdr.hpp"
#include "stlio/dds/dds_error.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/ros2_bag.hpp"

namespace fs = std::filesystem;
using namespace stlio;

namespace {

struct Ros1Data {
  std::vector<std::pair<int64_t, io::ImuMessage>> imu;  // receive time, message
  std::vector<std::pair<int64_t, io::PointCloud2Message>> clouds;
  std::string imu_topic, points_topic;
};

Ros1Data readRos1(const std::string& bag) {
  Ros1Data d;
  io::BagHandlers h;
  h.imu = [&](const std::string& t, int64_t r, const io::ImuMessage& m) {
    d.imu_topic = t;
    d.imu.emplace_back(r, m);
  };
  h.cloud = [&](const std::string& t, int64_t r, const io::PointCloud2Message& m) {
    d.points_topic = t;
    d.clouds.emplace_back(r, m);
  };
  io::BagReader(bag).read({}, h);
  return d;
}

}  // namespace

TEST_CASE("ROS 2 bags from an independent writer read back as the ROS 1 bag they came from") {
  const std::string dir = std::string(STLIO_TEST_DATA_DIR) + "/ros2_bags";
  const std::string ros1 = run::test::simulate(dir, "vlp16", 3.0);
  const std::string prefix = test::writeRos2Bags(dir, ros1);
  const Ros1Data expected = readRos1(ros1);
  REQUIRE(expected.clouds.size() >= 25);
  REQUIRE(expected.imu.size() >= 500);

  for (const std::string& file :
       {prefix + "-none.mcap", prefix + "-zstd.mcap", prefix + "-lz4.mcap", prefix + ".db3"}) {
    INFO(file);
    REQUIRE(io::isRos2Bag(file));
    const io::Ros2BagReader bag(file);
    std::map<std::string, io::Ros2Topic> topics;
    for (const io::Ros2Topic& t : bag.topics()) topics[t.name] = t;
    REQUIRE(topics.size() == 2);
    CHECK(topics[expected.imu_topic].type == "sensor_msgs/msg/Imu");
    CHECK(topics[expected.imu_topic].serialization_format == "cdr");
    CHECK(topics[expected.imu_topic].message_count == expected.imu.size());
    CHECK(topics[expected.points_topic].type == "sensor_msgs/msg/PointCloud2");
    CHECK(topics[expected.points_topic].message_count == expected.clouds.size());

    size_t n_imu = 0, n_cloud = 0;
    bool all_equal = true;
    bag.read({}, [&](const io::Ros2Message& m) {
      if (m.topic == expected.imu_topic) {
        const auto& [receive, want] = expected.imu.at(n_imu++);
        const io::ImuMessage got = dds::decodeCdr<io::ImuMessage>(m.data, m.size);
        all_equal &= m.log_time_ns == receive && got.header.stamp_ns == want.header.stamp_ns &&
                     got.header.frame_id == want.header.frame_id &&
                     got.angular_velocity == want.angular_velocity &&
                     got.linear_acceleration == want.linear_acceleration &&
                     got.orientation.coeffs() == want.orientation.coeffs() &&
                     got.linear_acceleration_covariance == want.linear_acceleration_covariance;
      } else {
        const auto& [receive, want] = expected.clouds.at(n_cloud++);
        const io::PointCloud2Message got = dds::decodeCdr<io::PointCloud2Message>(m.data, m.size);
        bool fields = got.fields.size() == want.fields.size();
        for (size_t i = 0; fields && i < got.fields.size(); ++i)
          fields = got.fields[i].name == want.fields[i].name &&
                   got.fields[i].offset == want.fields[i].offset &&
                   got.fields[i].datatype == want.fields[i].datatype &&
                   got.fields[i].count == want.fields[i].count;
        all_equal &= m.log_time_ns == receive && fields &&
                     got.header.stamp_ns == want.header.stamp_ns && got.width == want.width &&
                     got.height == want.height && got.point_step == want.point_step &&
                     got.row_step == want.row_step && got.is_dense == want.is_dense &&
                     got.data == want.data;
      }
    });
    CHECK(n_imu == expected.imu.size());
    CHECK(n_cloud == expected.clouds.size());
    CHECK(all_equal);
  }
}

TEST_CASE("broken ROS 2 bags and payloads are clear errors") {
  using Catch::Contains;
  const std::string dir = std::string(STLIO_TEST_DATA_DIR) + "/ros2_bags_broken";
  fs::create_directories(dir);
  std::ofstream(dir + "/not.mcap") << "this is not an MCAP file";
  CHECK_THROWS_WITH(io::Ros2BagReader(dir + "/not.mcap"), Contains("not an MCAP file"));
  std::ofstream(dir + "/not.db3") << "nor an sqlite database";
  CHECK_THROWS_AS(io::Ros2BagReader(dir + "/not.db3"), io::Ros2BagError);
  CHECK_THROWS_WITH(io::Ros2BagReader(dir + "/missing.mcap"), Contains("missing.mcap"));
  // An MCAP magic followed by a record cut short.
  std::ofstream cut(dir + "/cut.mcap", std::ios::binary);
  const char magic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n', '\x01',
                        '\x40', 0,   0,   0,   0,   0,   0,    0};
  cut.write(magic, sizeof magic);
  cut.close();
  CHECK_THROWS_WITH(io::Ros2BagReader(dir + "/cut.mcap"), Contains("truncated"));
  // Found by fuzz_mcap: sizes claiming hundreds of MB in a file of bytes were allocated before
  // the reader noticed. A record may not claim more than the file holds, nor a chunk more than
  // 1024 times its compressed size.
  const auto mcapWith = [&](const std::string& name, const std::vector<uint8_t>& record) {
    std::vector<uint8_t> bytes = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
    bytes.insert(bytes.end(), record.begin(), record.end());
    std::ofstream(dir + "/" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
    return dir + "/" + name;
  };
  const auto le = [](std::vector<uint8_t>& out, uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  std::vector<uint8_t> huge_record = {0x01};
  le(huge_record, uint64_t{1} << 29, 8);  // 512 MiB claimed, 4 bytes there
  le(huge_record, 0, 4);
  CHECK_THROWS_WITH(io::Ros2BagReader(mcapWith("huge_record.mcap", huge_record)),
                    Contains("536870912 bytes claimed, 4 left"));
  std::vector<uint8_t> chunk_content;
  le(chunk_content, 0, 8);             // message start time
  le(chunk_content, 0, 8);             // message end time
  le(chunk_content, uint64_t{1} << 29, 8);  // uncompressed size claimed
  le(chunk_content, 0, 4);             // CRC
  le(chunk_content, 4, 4);             // compression: "zstd"
  chunk_content.insert(chunk_content.end(), {'z', 's', 't', 'd'});
  le(chunk_content, 4, 8);             // 4 compressed bytes
  le(chunk_content, 0, 4);
  std::vector<uint8_t> chunk = {0x06};
  le(chunk, chunk_content.size(), 8);
  chunk.insert(chunk.end(), chunk_content.begin(), chunk_content.end());
  CHECK_THROWS_WITH(io::Ros2BagReader(mcapWith("huge_chunk.mcap", chunk)),
                    Contains("chunk claims 536870912 bytes from 4 zstd bytes"));
  // Also found by fuzz_mcap: an empty uncompressed chunk (valid) copied from a null pointer.
  std::vector<uint8_t> empty = {0x06};
  le(empty, 8 + 8 + 8 + 4 + 4 + 8, 8);
  empty.insert(empty.end(), 8 + 8 + 8 + 4 + 4 + 8, 0);  // times, sizes 0, CRC, no compression
  empty.push_back(0x0F);                // DataEnd
  le(empty, 4, 8);
  le(empty, 0, 4);
  const io::Ros2BagReader empty_chunk(mcapWith("empty_chunk.mcap", empty));
  CHECK(empty_chunk.topics().empty());

  const uint8_t short_payload[] = {0, 1, 0};
  CHECK_THROWS_WITH(dds::decodeCdr<io::ImuMessage>(short_payload, 3),
                    Contains("no data after the header"));
  const uint8_t header_only[] = {0, 1, 0, 0};  // found by fuzz_livox: an empty body
  CHECK_THROWS_WITH(dds::decodeCdr<dds::LivoxDriver2Message>(header_only, 4),
                    Contains("no data after the header"));
  const uint8_t xcdr2[] = {0, 7, 0, 0, 1, 2, 3, 4};
  CHECK_THROWS_WITH(dds::decodeCdr<io::ImuMessage>(xcdr2, sizeof xcdr2), Contains("encapsulation"));
  // A cloud whose data sequence claims more bytes than there are.
  std::vector<uint8_t> bad = {0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  bad.insert(bad.end(), {4, 0, 0, 0, 'a', 'b', 'c', 0, 1, 0, 0, 0, 1, 0, 0,    0,    0, 0,
                         0, 0, 0, 0, 0,   0,   0,   0, 0, 0, 0, 0, 0, 0, 0xff, 0xff, 0, 0});
  CHECK_THROWS_WITH(dds::decodeCdr<io::PointCloud2Message>(bad.data(), bad.size()),
                    Contains("malformed"));
}

TEST_CASE("a split rosbag2 folder plays its files in natural order (_2 before _10)") {
  const std::string dir = std::string(STLIO_TEST_DATA_DIR) + "/ros2_bags_split";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/metadata.yaml") << "rosbag2_bagfile_information:\n  version: 5\n";
  io::ImuMessage m;
  for (int part : {10, 2, 1}) {
    io::McapWriter w(dir + "/walk_" + std::to_string(part) + ".mcap");
    const uint16_t ch = w.addChannel("/imu", "sensor_msgs/msg/Imu", "");
    m.header.stamp_ns = int64_t{part} * 1000000000;
    w.write(ch, m.header.stamp_ns, dds::encodeCdr(m));
    w.close();
  }
  REQUIRE(io::isRos2Bag(dir));
  const io::Ros2BagReader bag(dir);
  REQUIRE(bag.topics().size() == 1);
  CHECK(bag.topics()[0].message_count == 3);
  std::vector<int64_t> stamps;
  bag.read({}, [&](const io::Ros2Message& msg) {
    stamps.push_back(dds::decodeCdr<io::ImuMessage>(msg.data, msg.size).header.stamp_ns);
  });
  CHECK(stamps == std::vector<int64_t>{1000000000, 2000000000, 10000000000});
}
