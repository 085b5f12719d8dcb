// Topic selection: explicit names win, else the only topic of each kind; ambiguity and absence
// are errors that list the candidates.
#include <catch2/catch.hpp>

#include "stlio/run/topic_selection.hpp"

using namespace stlio;
using run::TopicError;

namespace {

std::vector<io::BagTopic> bag(std::initializer_list<std::pair<const char*, const char*>> topics) {
  std::vector<io::BagTopic> out;
  for (const auto& [name, type] : topics) out.push_back({name, type, 10});
  return out;
}

std::string errorOf(const std::vector<io::BagTopic>& topics, const std::string& imu = "",
                    const std::string& points = "") {
  try {
    run::selectTopics(topics, imu, points);
  } catch (const TopicError& e) {
    return e.what();
  }
  FAIL("no TopicError");
  return {};
}

}  // namespace

TEST_CASE("the only IMU and the only cloud topic are found") {
  const auto s = run::selectTopics(bag({{"/imu/data", "sensor_msgs/Imu"},
                                        {"/velodyne_points", "sensor_msgs/PointCloud2"},
                                        {"/gps", "nav_msgs/Odometry"}}),
                                   "", "");
  CHECK(s.imu == "/imu/data");
  CHECK(s.points == "/velodyne_points");
  CHECK(s.points_kind == run::CloudKind::kPointCloud2);
  CHECK(s.imu_messages == 10);

  const auto l = run::selectTopics(
      bag({{"/livox/imu", "sensor_msgs/Imu"}, {"/livox/lidar", "livox_ros_driver2/CustomMsg"}}), "",
      "");
  CHECK(l.points == "/livox/lidar");
  CHECK(l.points_kind == run::CloudKind::kLivoxCustom);
  CHECK(l.points_datatype == "livox_ros_driver2/CustomMsg");
}

TEST_CASE("several candidates are an error naming them and the way out") {
  const auto topics = bag({{"/imu/data", "sensor_msgs/Imu"},
                           {"/velodyne_points", "sensor_msgs/PointCloud2"},
                           {"/livox/lidar", "livox_ros_driver/CustomMsg"},
                           {"/livox/imu", "sensor_msgs/Imu"}});
  CHECK_THAT(errorOf(topics), Catch::Contains("several IMU topics") &&
                                  Catch::Contains("/imu/data") && Catch::Contains("/livox/imu") &&
                                  Catch::Contains("--imu-topic"));
  CHECK_THAT(errorOf(topics, "/imu/data"),
             Catch::Contains("several point-cloud topics") && Catch::Contains("/velodyne_points") &&
                 Catch::Contains("/livox/lidar") && Catch::Contains("--points-topic"));
  // Explicit names resolve the ambiguity.
  const auto s = run::selectTopics(topics, "/livox/imu", "/livox/lidar");
  CHECK(s.imu == "/livox/imu");
  CHECK(s.points_kind == run::CloudKind::kLivoxCustom);
}

TEST_CASE("missing or mistyped topics are errors naming what the bag has") {
  CHECK_THAT(errorOf(bag({{"/points", "sensor_msgs/PointCloud2"}})),
             Catch::Contains("no IMU topic") && Catch::Contains("/points"));
  CHECK_THAT(errorOf(bag({{"/imu", "sensor_msgs/Imu"}})), Catch::Contains("no point-cloud topic"));
  CHECK_THAT(errorOf(bag({}), ""), Catch::Contains("topics: none"));
  const auto topics = bag({{"/imu", "sensor_msgs/Imu"}, {"/points", "sensor_msgs/PointCloud2"}});
  CHECK_THAT(errorOf(topics, "/imu0"),
             Catch::Contains("no topic '/imu0'") && Catch::Contains("/imu (sensor_msgs/Imu"));
  CHECK_THAT(errorOf(topics, "/points"),
             Catch::Contains("'/points' carries sensor_msgs/PointCloud2"));
  CHECK_THAT(errorOf(topics, "", "/imu"), Catch::Contains("'/imu' carries sensor_msgs/Imu"));
}
