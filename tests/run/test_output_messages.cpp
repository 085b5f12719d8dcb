// The per-scan output messages: label clouds copy the input's coordinates bit-exactly and keep
// its order; odometry reorders the covariance to ROS's (position, rotation).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "stlio/io/cloud_build.hpp"
#include "stlio/run/label_cloud.hpp"
#include "stlio/run/odometry_output.hpp"

using namespace stlio;

namespace {

constexpr double kPi = 3.14159265358979323846;

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// An organised 2 x 3 Ouster-like cloud: x y z at 0/4/8, intensity at 16, point_step 24.
io::PointCloud2Message organisedCloud() {
  io::PointCloud2Message c =
      io::makeCloud({io::makeField("x", 0, io::PointFieldType::kFloat32),
                     io::makeField("y", 4, io::PointFieldType::kFloat32),
                     io::makeField("z", 8, io::PointFieldType::kFloat32),
                     io::makeField("intensity", 16, io::PointFieldType::kFloat32)},
                    24, 3, 2);
  c.header.stamp_ns = 1700000000123456789;
  c.header.frame_id = "os_sensor";
  for (size_t i = 0; i < 6; ++i) {
    io::setField<float>(c, i, 0, 0.1f * static_cast<float>(i) + 1e-7f);
    io::setField<float>(c, i, 4, -2.5f * static_cast<float>(i));
    io::setField<float>(c, i, 8, 1.0f / 3.0f);
  }
  io::setField<float>(c, 4, 0, std::numeric_limits<float>::quiet_NaN());
  return c;
}

}  // namespace

TEST_CASE("label clouds keep the input's layout, order and exact coordinates") {
  const io::PointCloud2Message in = organisedCloud();
  io::PointCloud2Message out = run::labelCloudFrom(in);
  CHECK(out.header.stamp_ns == in.header.stamp_ns);
  CHECK(out.header.frame_id == "os_sensor");
  CHECK(out.height == 2);
  CHECK(out.width == 3);
  REQUIRE(out.fields.size() == 4);
  CHECK(out.fields[3].name == "label");
  CHECK(out.fields[3].datatype == static_cast<uint8_t>(io::PointFieldType::kUInt8));
  for (size_t i = 0; i < 6; ++i) {
    for (uint32_t off : {0u, 4u, 8u})
      CHECK(bits(io::getField<float>(out, i, off)) == bits(io::getField<float>(in, i, off)));
    CHECK(io::getField<uint8_t>(out, i, run::kLabelOffset) == kFiltered);
  }
  CHECK(std::isnan(io::getField<float>(out, 4, 0)));

  CHECK(run::setLabels(out, {0, 0, 3, 0, 3, 0}));
  CHECK(io::getField<uint8_t>(out, 0, run::kLabelOffset) == kStatic);
  CHECK(io::getField<uint8_t>(out, 2, run::kLabelOffset) == kFiltered);
  // A wrong count never mislabels: everything FILTERED.
  CHECK_FALSE(run::setLabels(out, {0, 0}));
  CHECK(io::getField<uint8_t>(out, 0, run::kLabelOffset) == kFiltered);
}

TEST_CASE("an unreadable cloud still gets its labels message") {
  io::PointCloud2Message bad = organisedCloud();
  bad.fields.erase(bad.fields.begin() + 1);  // no y: CloudLayout refuses it
  const io::PointCloud2Message out = run::labelCloudFrom(bad);
  CHECK(run::labelPointCount(out) == 6);
  CHECK(std::isnan(io::getField<float>(out, 0, 0)));
  CHECK(io::getField<uint8_t>(out, 5, run::kLabelOffset) == kFiltered);

  bad.data.resize(3);  // fewer bytes than points: nothing left to trust
  CHECK(run::labelPointCount(run::labelCloudFrom(bad)) == 0);
}

TEST_CASE("Livox CustomMsg points become a label cloud in their order") {
  io::LivoxCustomMessage m;
  m.header.stamp_ns = 1700000000000000000;
  m.header.frame_id = "livox_frame";
  m.points.resize(3);
  for (int i = 0; i < 3; ++i) m.points[i].x = static_cast<float>(i) + 0.25f;
  const io::PointCloud2Message out = run::labelCloudFrom(m);
  CHECK(out.width == 3);
  CHECK(out.header.frame_id == "livox_frame");
  CHECK(io::getField<float>(out, 2, 0) == 2.25f);
}

TEST_CASE("odometry: stamp, covariance order and twist frame") {
  CHECK(run::secondsToNs(1700000000.5) == 1700000000500000000);
  CHECK(run::secondsToNs(12.000000001) == 12000000001);

  ScanResult r;
  r.time = 1700000000.25;
  r.has_pose = true;
  r.world_T_body = Eigen::Isometry3d::Identity();
  r.world_T_body.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).matrix();
  r.world_T_body.translation() = Eigen::Vector3d(1, 2, 3);
  r.velocity = Eigen::Vector3d(1, 0, 0);  // world x = body -y after a 90 deg yaw
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) r.pose_cov(i, j) = 10 * i + j;  // rows: rx ry rz x y z
  const io::OdometryMessage o = run::toOdometry(r, run::OutputConfig{});
  CHECK(o.header.stamp_ns == 1700000000250000000);
  CHECK(o.header.frame_id == "odom");
  CHECK(o.child_frame_id == "base_link");
  CHECK(o.position.isApprox(Eigen::Vector3d(1, 2, 3)));
  CHECK(o.linear_velocity.isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  CHECK(o.pose_covariance[0] == 33);     // (x, x) = core (3, 3)
  CHECK(o.pose_covariance[3] == 30);     // (x, rx) = core (3, 0)
  CHECK(o.pose_covariance[3 * 6] == 3);  // (rx, x) = core (0, 3)
  CHECK(o.pose_covariance[5 * 6 + 5] == 22);
  const io::StampedPose p = run::toStampedPose(r);
  CHECK(p.time == r.time);
  CHECK(p.orientation.isApprox(Eigen::Quaterniond(r.world_T_body.rotation())));
}
