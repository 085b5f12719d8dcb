// Writes the fuzzers' seed inputs: small valid examples of every input kind, so fuzzing starts
// from the formats' structure instead of from nothing. Usage: fuzz_seeds OUTDIR (creates
// OUTDIR/<target>/...). Run by tools/fuzz.sh before fuzzing.
#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "stlio/dds/cdr.hpp"
#include "stlio/dds/stlio_messages.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/cloud_build.hpp"
#include "stlio/io/ros2_bag.hpp"

namespace {

using namespace stlio;
namespace fs = std::filesystem;

constexpr int64_t kStamp = 1700000000000000000;

// A Velodyne-layout cloud (x y z intensity float32, ring uint16, time float32; step 22) of a
// few points on a wall, or an Ouster-layout one (t uint32 ns).
io::PointCloud2Message cloud(bool ouster, uint32_t points) {
  using io::PointFieldType;
  std::vector<io::PointField> fields = {io::makeField("x", 0, PointFieldType::kFloat32),
                                        io::makeField("y", 4, PointFieldType::kFloat32),
                                        io::makeField("z", 8, PointFieldType::kFloat32)};
  if (ouster)
    fields.push_back(io::makeField("t", 12, PointFieldType::kUInt32));
  else
    fields.insert(fields.end(), {io::makeField("intensity", 12, PointFieldType::kFloat32),
                                 io::makeField("ring", 16, PointFieldType::kUInt16),
                                 io::makeField("time", 18, PointFieldType::kFloat32)});
  io::PointCloud2Message m = io::makeCloud(fields, ouster ? 16 : 22, points);
  m.header = {kStamp, "lidar"};
  for (uint32_t i = 0; i < points; ++i) {
    const float xyz[3] = {5.0f, 0.1f * static_cast<float>(i), 0.05f * static_cast<float>(i % 4)};
    uint8_t* p = m.data.data() + io::pointByteOffset(m, i);
    std::memcpy(p, xyz, sizeof xyz);
    if (ouster) {
      const uint32_t t = i * 1000;
      std::memcpy(p + 12, &t, 4);
    } else {
      const uint16_t ring = static_cast<uint16_t>(i % 16);
      const float time = 1e-4f * static_cast<float>(i);
      std::memcpy(p + 16, &ring, 2);
      std::memcpy(p + 18, &time, 4);
    }
  }
  return m;
}

io::ImuMessage imu() {
  io::ImuMessage m;
  m.header = {kStamp, "imu"};
  m.linear_acceleration = Eigen::Vector3d(0, 0, 9.81);
  return m;
}

dds::LivoxDriver2Message livox(uint32_t points) {
  dds::LivoxDriver2Message m;
  m.header = {kStamp, "livox"};
  m.timebase = static_cast<uint64_t>(kStamp);
  for (uint32_t i = 0; i < points; ++i)
    m.points.push_back({i * 10000, 8.0f, 0.2f * static_cast<float>(i), 0.1f, 50, 0, 1});
  m.point_num = points;
  return m;
}

void writeFile(const fs::path& path, const std::vector<uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// The first byte selects fuzz_pointcloud2's decoder options (0: automatic time convention).
std::vector<uint8_t> withOptions(uint8_t options, std::vector<uint8_t> cdr) {
  cdr.insert(cdr.begin(), options);
  return cdr;
}

// A rosbag2 sqlite3 file (its topics and messages tables, as rosbag2 writes them) with one
// message per topic. Without a valid file to mutate, fuzz_db3 only ever met "not a database".
struct Db3Message {
  std::string topic, type;
  std::vector<uint8_t> cdr;
};

void writeDb3(const fs::path& path, const std::vector<Db3Message>& messages) {
  fs::remove(path);
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) throw std::runtime_error("cannot create db3");
  const auto exec = [&](const std::string& sql) {
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("db3 seed: ") + sqlite3_errmsg(db));
  };
  exec(
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
      "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)");
  exec(
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
      "timestamp INTEGER NOT NULL, data BLOB NOT NULL)");
  for (size_t i = 0; i < messages.size(); ++i) {
    const Db3Message& m = messages[i];
    const std::string id = std::to_string(i + 1);
    exec("INSERT INTO topics VALUES(" + id + ", '" + m.topic + "', '" + m.type + "', 'cdr', '')");
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1,
                       &stmt, nullptr);
    sqlite3_bind_int64(stmt, 1, static_cast<sqlite3_int64>(i + 1));
    sqlite3_bind_int64(stmt, 2, kStamp);
    sqlite3_bind_blob(stmt, 3, m.cdr.data(), static_cast<int>(m.cdr.size()), SQLITE_TRANSIENT);
    const int rc = sqlite3_step(stmt);
    sqlite3_finalize(stmt);
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string("db3 seed: ") + sqlite3_errmsg(db));
  }
  sqlite3_close(db);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUTDIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  writeFile(out / "fuzz_pointcloud2" / "velodyne",
            withOptions(0, dds::encodeCdr(cloud(false, 24))));
  writeFile(out / "fuzz_pointcloud2" / "ouster", withOptions(2, dds::encodeCdr(cloud(true, 8))));
  writeFile(out / "fuzz_livox" / "custom", dds::encodeCdr(livox(10)));

  fs::create_directories(out / "fuzz_ros1_bag");
  {
    io::BagWriter bag((out / "fuzz_ros1_bag" / "small.bag").string());
    bag.write("/imu", kStamp, imu());
    bag.write("/points", kStamp, cloud(false, 8));
  }
  fs::create_directories(out / "fuzz_mcap");
  {
    io::McapWriter mcap((out / "fuzz_mcap" / "small.mcap").string());
    const uint16_t imu_channel = mcap.addChannel("/imu", "sensor_msgs/msg/Imu", "");
    const uint16_t cloud_channel = mcap.addChannel("/points", "sensor_msgs/msg/PointCloud2", "");
    mcap.write(imu_channel, kStamp, dds::encodeCdr(imu()));
    mcap.write(cloud_channel, kStamp, dds::encodeCdr(cloud(false, 8)));
    mcap.close();
  }
  fs::create_directories(out / "fuzz_db3");
  writeDb3(out / "fuzz_db3" / "small.db3",
           {{"/imu", "sensor_msgs/msg/Imu", dds::encodeCdr(imu())},
            {"/points", "sensor_msgs/msg/PointCloud2", dds::encodeCdr(cloud(false, 8))}});
  std::cout << "seeds written to " << out.string() << "\n";
  return 0;
}
