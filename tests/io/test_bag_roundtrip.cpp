// BagWriter -> BagReader round trip (exact), and the same bags checked by the reference rosbag
// implementation (write_reference_bags.py verify). The messages follow roundtrip_formula.py.
#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "stlio/io/bag.hpp"
#include "stlio/io/cloud_build.hpp"
#include "thrown_message.hpp"

namespace {

using namespace stlio::io;
using Catch::Matchers::Contains;
using stlio::io::test::thrownMessage;
constexpr int64_t kReceiveDelayNs = 1000;

template <size_t N, class F>
std::array<double, N> fill(F f) {
  std::array<double, N> a{};
  for (size_t k = 0; k < N; ++k) a[k] = f(static_cast<double>(k));
  return a;
}

ImuMessage imu(int i) {
  ImuMessage m;
  m.header = {1700000000'000000000 + i * 5'000'000, "imu_link"};
  m.orientation = Eigen::Quaterniond(0.5 + 0.125 * i, -0.5, 0.25, 0.625);
  m.angular_velocity = {0.25 * i, -0.5, 3.0};
  m.linear_acceleration = {0.125 * i, -0.0625, 9.8125};
  m.orientation_covariance = fill<9>([i](double k) { return i + 0.5 * k; });
  m.angular_velocity_covariance = fill<9>([](double k) { return -0.25 * k; });
  m.linear_acceleration_covariance = fill<9>([i](double k) { return 0.125 * k + i; });
  return m;
}

PointCloud2Message cloud(int j) {
  PointCloud2Message m = makeCloud(
      {makeField("x", 0, PointFieldType::kFloat32), makeField("y", 4, PointFieldType::kFloat32),
       makeField("z", 8, PointFieldType::kFloat32),
       makeField("intensity", 12, PointFieldType::kFloat32),
       makeField("ring", 16, PointFieldType::kUInt16),
       makeField("time", 18, PointFieldType::kFloat32)},
      22, 10);
  m.header = {1700000000'050000000 + j * 100'000'000, "velodyne"};
  for (size_t b = 0; b < m.data.size(); ++b) m.data[b] = static_cast<uint8_t>((b * 7 + j) & 0xFF);
  return m;
}

LivoxCustomMessage livox(int k) {
  LivoxCustomMessage m;
  m.header = {1700000000'200000000 + k * 50'000'000, "livox_frame"};
  m.timebase = static_cast<uint64_t>(m.header.stamp_ns);
  m.point_num = 8;
  m.lidar_id = static_cast<uint8_t>(2 + k);
  m.rsvd = {7, 8, 9};
  for (uint32_t q = 0; q < 8; ++q) {
    m.points.push_back({1000 * q + k, 0.5f * q, -0.25f * q, 1.5f, static_cast<uint8_t>(10 * q),
                        static_cast<uint8_t>(q % 4), static_cast<uint8_t>(q % 6)});
  }
  return m;
}

OdometryMessage odometry(int o) {
  OdometryMessage m;
  m.header = {1700000000'300000000 + o * 100'000'000, "odom"};
  m.child_frame_id = "base_link";
  m.position = {1.0 + o, 2.5, -3.75};
  m.orientation = Eigen::Quaterniond(0.875, 0.125 * o, -0.25, 0.5);
  m.pose_covariance = fill<36>([o](double k) { return 0.0625 * k + o; });
  m.linear_velocity = {0.5, -0.5 * o, 0.25};
  m.angular_velocity = {0.0625, 0.125, -0.1875 * o};
  m.twist_covariance = fill<36>([](double k) { return -0.5 * k; });
  return m;
}

void writeBag(const std::string& path, BagCompression compression) {
  BagWriter writer(path, compression);
  for (int i = 0; i < 3; ++i)
    writer.write("/imu", imu(i).header.stamp_ns + kReceiveDelayNs, imu(i));
  for (int j = 0; j < 2; ++j) {
    writer.write("/points", cloud(j).header.stamp_ns + kReceiveDelayNs, cloud(j));
  }
  writer.write("/livox", livox(0).header.stamp_ns + kReceiveDelayNs, livox(0), LivoxDriver::kV1);
  writer.write("/livox2", livox(1).header.stamp_ns + kReceiveDelayNs, livox(1), LivoxDriver::kV2);
  for (int o = 0; o < 2; ++o) {
    writer.write("/odom", odometry(o).header.stamp_ns + kReceiveDelayNs, odometry(o));
  }
  writer.close();
}

bool sameHeader(const Header& a, const Header& b) {
  return a.stamp_ns == b.stamp_ns && a.frame_id == b.frame_id;
}

void readBackExact(const std::string& path) {
  BagReader reader(path);
  const std::vector<BagTopic> topics = reader.topics();
  REQUIRE(topics.size() == 5);
  CHECK(topics[0].name == "/imu");
  CHECK(topics[0].datatype == "sensor_msgs/Imu");
  CHECK(topics[0].message_count == 3);
  CHECK(topics[1].datatype == "livox_ros_driver/CustomMsg");
  CHECK(topics[2].datatype == "livox_ros_driver2/CustomMsg");
  CHECK(topics[3].datatype == "nav_msgs/Odometry");
  CHECK(topics[4].datatype == "sensor_msgs/PointCloud2");
  int n_imu = 0, n_cloud = 0, n_livox = 0, n_odom = 0;
  std::vector<std::string> order;
  BagHandlers h;
  h.imu = [&](const std::string& t, int64_t r, const ImuMessage& m) {
    order.push_back(t);
    const ImuMessage e = imu(n_imu++);
    CHECK(r == e.header.stamp_ns + kReceiveDelayNs);
    CHECK(sameHeader(m.header, e.header));
    CHECK(m.orientation.coeffs() == e.orientation.coeffs());
    CHECK(m.angular_velocity == e.angular_velocity);
    CHECK(m.linear_acceleration == e.linear_acceleration);
    CHECK(m.orientation_covariance == e.orientation_covariance);
    CHECK(m.angular_velocity_covariance == e.angular_velocity_covariance);
    CHECK(m.linear_acceleration_covariance == e.linear_acceleration_covariance);
  };
  h.cloud = [&](const std::string& t, int64_t, const PointCloud2Message& m) {
    order.push_back(t);
    const PointCloud2Message e = cloud(n_cloud++);
    CHECK(sameHeader(m.header, e.header));
    CHECK((m.height == e.height && m.width == e.width && m.point_step == e.point_step &&
           m.row_step == e.row_step && m.is_bigendian == e.is_bigendian &&
           m.is_dense == e.is_dense));
    REQUIRE(m.fields.size() == e.fields.size());
    for (size_t f = 0; f < e.fields.size(); ++f) {
      CHECK((m.fields[f].name == e.fields[f].name && m.fields[f].offset == e.fields[f].offset &&
             m.fields[f].datatype == e.fields[f].datatype && m.fields[f].count == 1));
    }
    CHECK(m.data == e.data);
  };
  h.livox = [&](const std::string& t, int64_t, const LivoxCustomMessage& m) {
    order.push_back(t);
    const LivoxCustomMessage e = livox(n_livox++);
    CHECK(sameHeader(m.header, e.header));
    CHECK((m.timebase == e.timebase && m.point_num == e.point_num && m.lidar_id == e.lidar_id &&
           m.rsvd == e.rsvd));
    REQUIRE(m.points.size() == e.points.size());
    for (size_t q = 0; q < e.points.size(); ++q) {
      const LivoxPoint &a = m.points[q], &b = e.points[q];
      CHECK((a.offset_time == b.offset_time && a.x == b.x && a.y == b.y && a.z == b.z &&
             a.reflectivity == b.reflectivity && a.tag == b.tag && a.line == b.line));
    }
  };
  h.odometry = [&](const std::string& t, int64_t, const OdometryMessage& m) {
    order.push_back(t);
    const OdometryMessage e = odometry(n_odom++);
    CHECK(sameHeader(m.header, e.header));
    CHECK(m.child_frame_id == e.child_frame_id);
    CHECK(m.position == e.position);
    CHECK(m.orientation.coeffs() == e.orientation.coeffs());
    CHECK(m.pose_covariance == e.pose_covariance);
    CHECK(m.linear_velocity == e.linear_velocity);
    CHECK(m.angular_velocity == e.angular_velocity);
    CHECK(m.twist_covariance == e.twist_covariance);
  };
  reader.read({}, h);
  CHECK((n_imu == 3 && n_cloud == 2 && n_livox == 2 && n_odom == 2));
  // Bag time order: all IMU stamps precede the clouds, which precede livox and odometry.
  CHECK(order == std::vector<std::string>{"/imu", "/imu", "/imu", "/points", "/points", "/livox",
                                          "/livox2", "/odom", "/odom"});
}

std::string runReferenceVerify(const std::string& bag, int& status) {
  const std::string command = std::string(STLIO_REFERENCE_PYTHON) + " -E -B " +
                              STLIO_IO_TEST_SOURCE_DIR + "/write_reference_bags.py verify " + bag +
                              " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  status = pclose(pipe);
  return output;
}

void roundTrip(const std::string& name, BagCompression compression) {
  const std::string path = std::string(STLIO_TEST_DATA_DIR) + "/roundtrip_" + name + ".bag";
  writeBag(path, compression);
  readBackExact(path);
  int status = -1;
  const std::string output = runReferenceVerify(path, status);
  INFO(output);
  CHECK(status == 0);
  CHECK_THAT(output, Contains("OK"));
}

}  // namespace

TEST_CASE("BagWriter round trip, uncompressed, checked by python3-rosbag", "[io][bag]") {
  roundTrip("none", BagCompression::kNone);
}
TEST_CASE("BagWriter round trip, bz2, checked by python3-rosbag", "[io][bag]") {
  roundTrip("bz2", BagCompression::kBz2);
}
TEST_CASE("BagWriter round trip, lz4, checked by python3-rosbag", "[io][bag]") {
  roundTrip("lz4", BagCompression::kLz4);
}

TEST_CASE("bag errors name the file and the cause", "[io][bag]") {
  const std::string dir = std::string(STLIO_TEST_DATA_DIR);
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader(dir + "/missing.bag"); }),
             Contains("missing.bag"));
  std::ofstream(dir + "/not_a_bag.bag") << "hello";
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader(dir + "/not_a_bag.bag"); }),
             Contains("not_a_bag.bag"));

  const std::string path = dir + "/errors.bag";
  {
    BagWriter writer(path);
    writer.write("/imu", 10, imu(0));
    CHECK_THAT(thrownMessage<BagError>([&] { writer.write("/imu", 20, odometry(0)); }),
               Contains("already carries sensor_msgs/Imu"));
    CHECK_THAT(thrownMessage<BagError>([&] { writer.write("/odom", -5, odometry(0)); }),
               Contains("-5 ns"));
    writer.close();
    CHECK_THAT(thrownMessage<BagError>([&] { writer.write("/imu", 30, imu(1)); }),
               Contains("closed"));
  }
  BagReader reader(path);
  BagHandlers none;
  CHECK_THAT(thrownMessage<BagError>([&] { reader.read({}, none); }),
             Contains("'/imu' (sensor_msgs/Imu)") && Contains("no handler"));
  none.imu = [](const std::string&, int64_t, const ImuMessage&) {};
  CHECK_THAT(thrownMessage<BagError>([&] { reader.read({"/lidar"}, none); }),
             Contains("no topic '/lidar'") && Contains("topics: /imu"));
}

TEST_CASE("a bag whose record framing is corrupt is refused before rosbag parses it", "[io][bag]") {
  // roscpp's header parser trusts field lengths: under ASan a field longer than its header was a
  // heap overflow (fuzz_ros1_bag). Each case is a version 2.0 magic and one broken record.
  const auto le32 = [](uint32_t v) {
    return std::string{static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 24)};
  };
  const std::string magic = "#ROSBAG V2.0\n";
  const std::string op = le32(4) + std::string("op=") + '\x03';
  struct Case {
    const char* what;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"field longer than its header", magic + le32(8) + le32(1024) + "op=\x03",
       "a header field of 1024 bytes runs past its header"},
      {"field without '='", magic + le32(8) + le32(4) + "op_x" + le32(0),
       "a header field without '='"},
      {"header past the file", magic + le32(4096) + op, "runs past the file"},
      {"data past the file", magic + le32(8) + op + le32(100) + "abc",
       "a record's data of 100 bytes runs past the file"},
      {"cut-off data length", magic + le32(8) + op + "\x01", "data length is cut off"},
  };
  // rosbag reads "#ROS%s V%d.%d": this first line is version 2.0 to it too.
  const std::string odd_magic = "#ROSBAGbase#ROSBAG V2.0\n";
  const std::string path = std::string(STLIO_TEST_DATA_DIR) + "/corrupt_framing.bag";
  for (const Case& c : cases) {
    INFO(c.what);
    {
      std::ofstream out(path, std::ios::binary);
      out << c.bytes;
    }
    const std::string message = thrownMessage<BagError>([&] { BagReader reader(path); });
    CHECK_THAT(message, Catch::Contains(c.message) && Catch::Contains("byte 13"));
  }
  {
    std::ofstream out(path, std::ios::binary);
    out << odd_magic + le32(8) + le32(1024) + "op=\x03";
  }
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
             Catch::Contains("runs past its header") && Catch::Contains("byte 24"));

  // An index entry must point at a record of the chunk before it (rosbag reads there blindly).
  const std::string inner = le32(8) + le32(4) + "op=\x02" + le32(0);
  const std::string chunk_header = le32(4) + "op=\x05" + le32(16) + "compression=none" + le32(9) +
                                   "size=" + le32(static_cast<uint32_t>(inner.size()));
  const std::string chunk = le32(static_cast<uint32_t>(chunk_header.size())) + chunk_header +
                            le32(static_cast<uint32_t>(inner.size())) + inner;
  const std::string index_header = le32(4) + "op=\x04" + le32(10) + "count=" + le32(1);
  const auto indexTo = [&](uint32_t offset) {
    return le32(static_cast<uint32_t>(index_header.size())) + index_header + le32(12) + le32(1) +
           le32(0) + le32(offset);
  };
  {
    std::ofstream out(path, std::ios::binary);
    out << magic + chunk + indexTo(7);
  }
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
             Catch::Contains("an index entry points to chunk offset 7"));
  // rosbag seeks to the file header's index_pos and parses a record header there.
  {
    const std::string fields = le32(4) + "op=\x03" + le32(18) + "index_pos=" + le32(5) + le32(0);
    std::ofstream out(path, std::ios::binary);
    out << magic + le32(static_cast<uint32_t>(fields.size())) + fields + le32(0);
  }
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
             Catch::Contains("the index position 5 is not the start of a record"));
  {
    std::ofstream out(path, std::ios::binary);
    out << magic + chunk + indexTo(0);  // framed right: whatever rosbag says, not this
  }
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
             !Catch::Contains("index entry"));

  // Compressed chunks: rosbag decompresses them and parses their records just as trustingly.
  const auto compressedChunk = [&](const std::string& compression, const std::string& content,
                                   uint32_t size) {
    std::string packed(content.size() * 2 + 1024, '\0');
    unsigned int packed_size = static_cast<unsigned int>(packed.size());
    std::string plain = content;
    if (compression == "bz2") {
      REQUIRE(BZ2_bzBuffToBuffCompress(packed.data(), &packed_size, plain.data(),
                                       static_cast<unsigned int>(plain.size()), 9, 0,
                                       30) == BZ_OK);
    } else if (compression == "lz4") {
      REQUIRE(roslz4_buffToBuffCompress(plain.data(), static_cast<unsigned int>(plain.size()),
                                        packed.data(), &packed_size, 6) == ROSLZ4_OK);
    } else {
      packed = content;  // not compressed at all: garbage to the decompressor
      packed_size = static_cast<unsigned int>(content.size());
    }
    packed.resize(packed_size);
    const std::string header = le32(4) + "op=\x05" +
                               le32(static_cast<uint32_t>(12 + compression.size())) +
                               "compression=" + compression + le32(9) + "size=" + le32(size);
    return le32(static_cast<uint32_t>(header.size())) + header +
           le32(static_cast<uint32_t>(packed.size())) + packed;
  };
  const std::string broken_inner = le32(8) + le32(1024) + "op=\x02" + le32(0);
  for (const std::string compression : {"bz2", "lz4"}) {
    INFO(compression);
    const auto size = static_cast<uint32_t>(broken_inner.size());
    {
      std::ofstream out(path, std::ios::binary);
      out << magic + compressedChunk(compression, broken_inner, size);
    }
    CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
               Catch::Contains("runs past its header") && Catch::Contains("chunk byte 0"));
    {
      std::ofstream out(path, std::ios::binary);
      out << magic + compressedChunk(compression, inner, static_cast<uint32_t>(inner.size())) +
                 indexTo(7);
    }
    CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
               Catch::Contains("an index entry points to chunk offset 7"));
    {
      std::ofstream out(path, std::ios::binary);
      out << magic + compressedChunk(compression, inner, static_cast<uint32_t>(inner.size() + 5));
    }
    CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
               Catch::Contains("decompress"));
  }
  {
    std::ofstream out(path, std::ios::binary);
    out << magic + compressedChunk("bz2 ", inner, static_cast<uint32_t>(inner.size()));
  }
  CHECK_THAT(thrownMessage<BagError>([&] { BagReader reader(path); }),
             !Catch::Contains("decompress"));  // an unknown compression: rosbag's own error
  std::remove(path.c_str());
}
