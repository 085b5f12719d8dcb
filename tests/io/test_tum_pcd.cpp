// TUM trajectories and PCD files: exact round trips and clear errors.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <random>

#include "stlio/io/pcd.hpp"
#include "stlio/io/tum.hpp"
#include "thrown_message.hpp"

namespace {

using namespace stlio::io;
using Catch::Matchers::Contains;
using stlio::io::test::thrownMessage;

const std::string kDir = std::string(STLIO_TEST_DATA_DIR) + "/";

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

uint64_t bits(double v) {
  uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

}  // namespace

TEST_CASE("TUM round trip is bit-exact", "[io][tum]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  std::vector<StampedPose> poses;
  for (int i = 0; i < 200; ++i) {
    StampedPose p;
    p.time = 1700000000.0 + i * 0.1 + u(rng) * 1e-7;
    p.position = {u(rng), u(rng) * 1e-9, u(rng) * 1e6};
    p.orientation = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    poses.push_back(p);
  }
  poses[0].time = 0.0;
  poses[1].position.x() = 5e-324;  // denormal
  poses[2].position.y() = -0.0;
  writeTum(kDir + "roundtrip.tum", poses);
  const std::vector<StampedPose> back = readTum(kDir + "roundtrip.tum");
  REQUIRE(back.size() == poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    CHECK(bits(back[i].time) == bits(poses[i].time));
    for (int k = 0; k < 3; ++k) CHECK(bits(back[i].position[k]) == bits(poses[i].position[k]));
    for (int k = 0; k < 4; ++k) {
      CHECK(bits(back[i].orientation.coeffs()[k]) == bits(poses[i].orientation.coeffs()[k]));
    }
  }
}

TEST_CASE("TUM reading: comments, column order, malformed lines", "[io][tum]") {
  writeText(kDir + "ok.tum", "# t x y z qx qy qz qw\n\n1.5 1 2 3 0.1 0.2 0.3 0.9\n");
  const std::vector<StampedPose> poses = readTum(kDir + "ok.tum");
  REQUIRE(poses.size() == 1);
  CHECK(poses[0].time == 1.5);
  CHECK(poses[0].position == Eigen::Vector3d(1, 2, 3));
  CHECK(poses[0].orientation.x() == 0.1);
  CHECK(poses[0].orientation.w() == 0.9);

  writeText(kDir + "short.tum", "# header\n1 2 3 4 5 6 7 8\n1 2 3\n");
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readTum(kDir + "short.tum"); }),
             Contains("short.tum:3:") && Contains("expected 8 numbers") && Contains("found 3"));
  writeText(kDir + "word.tum", "1 2 3 4 5 6 7 abc\n");
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readTum(kDir + "word.tum"); }),
             Contains("word.tum:1:") && Contains("'abc' is not a number"));
  writeText(kDir + "nan.tum", "1 2 3 nan 5 6 7 8\n");
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readTum(kDir + "nan.tum"); }),
             Contains("non-finite"));
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readTum(kDir + "absent.tum"); }),
             Contains("absent.tum"));
}

TEST_CASE("PCD round trip keeps points and VIEWPOINT exactly", "[io][pcd]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-100.f, 100.f);
  std::vector<PcdPoint> points(1000);
  for (PcdPoint& p : points) p = {u(rng), u(rng), u(rng), u(rng) > 0.f ? 1.f : 0.f};
  points[3].x = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d t(1234.56789012345, -0.1, 5e-7);
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.3, -0.2, 0.9, 0.1).normalized();
  writePcd(kDir + "frame.pcd", points, t, q);

  const PcdCloud cloud = readPcd(kDir + "frame.pcd");
  CHECK(cloud.has_intensity);
  CHECK(cloud.width == 1000);
  CHECK(cloud.height == 1);
  REQUIRE(cloud.points.size() == points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (i == 3) {
      CHECK(std::isnan(cloud.points[i].x));
      continue;
    }
    CHECK((cloud.points[i].x == points[i].x && cloud.points[i].y == points[i].y &&
           cloud.points[i].z == points[i].z && cloud.points[i].intensity == points[i].intensity));
  }
  CHECK(cloud.viewpoint_position == t);
  CHECK(cloud.viewpoint_orientation.coeffs() == q.coeffs());

  // The header is the benchmark's: binary, fields x y z intensity, VIEWPOINT tx ty tz qw qx qy qz.
  std::ifstream in(kDir + "frame.pcd");
  std::string header((std::istreambuf_iterator<char>(in)), {});
  header.resize(header.find("DATA binary") + 11);
  CHECK_THAT(header, Contains("VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F"));
  CHECK_THAT(header, Contains("VIEWPOINT 1234.56789012345 -0.1 5e-07 "));

  writePcd(kDir + "empty.pcd", {});
  CHECK(readPcd(kDir + "empty.pcd").points.empty());
}

TEST_CASE("PCD reading: other field orders and types, ascii, no intensity", "[io][pcd]") {
  writeText(kDir + "ascii.pcd",
            "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity z rgb y x\nSIZE 1 8 4 4 2\n"
            "TYPE U F U F I\nCOUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
            "VIEWPOINT 1 2 3 1 0 0 0\nPOINTS 2\nDATA ascii\n"
            "7 0.25 4282664004 -1.5 3\n200 -8 0 2.75 -4\n");
  const PcdCloud a = readPcd(kDir + "ascii.pcd");
  REQUIRE(a.points.size() == 2);
  CHECK(a.has_intensity);
  CHECK((a.points[0].x == 3.f && a.points[0].y == -1.5f && a.points[0].z == 0.25f &&
         a.points[0].intensity == 7.f));
  CHECK((a.points[1].x == -4.f && a.points[1].y == 2.75f && a.points[1].z == -8.f &&
         a.points[1].intensity == 200.f));
  CHECK(a.viewpoint_position == Eigen::Vector3d(1, 2, 3));

  writeText(kDir + "xyz.pcd",
            "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
            "POINTS 1\nDATA ascii\n1 2 3\n");
  const PcdCloud b = readPcd(kDir + "xyz.pcd");
  CHECK(!b.has_intensity);
  REQUIRE(b.points.size() == 1);
  CHECK(b.points[0].intensity == 0.f);
  CHECK(b.viewpoint_orientation.coeffs() == Eigen::Quaterniond::Identity().coeffs());

  writeText(kDir + "noz.pcd",
            "VERSION .7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
            "POINTS 1\nDATA ascii\n1 2\n");
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readPcd(kDir + "noz.pcd"); }),
             Contains("noz.pcd") && Contains("'z'"));
  writeText(kDir + "garbage.pcd", "not a point cloud\n");
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readPcd(kDir + "garbage.pcd"); }),
             Contains("garbage.pcd"));
  CHECK_THAT(thrownMessage<std::runtime_error>([&] { readPcd(kDir + "absent.pcd"); }),
             Contains("absent.pcd"));
}
