// stlio-replay BAG: publishes a ROS 1 bag's IMU and point clouds on DDS (ROS 2 types).
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <iostream>

#include "replay.hpp"

int main(int argc, char** argv) {
  stlio::replay::ReplayOptions o;
  CLI::App app{"stlio-replay: publish a recording's IMU and point clouds on DDS"};
  app.add_option("bag", o.bag, "ROS 1 bag, ROS 2 bag (.mcap, .db3) or rosbag2 folder")->required();
  app.add_option("--imu-topic", o.imu_topic, "bag IMU topic (default: the only one)");
  app.add_option("--points-topic", o.points_topic, "bag point-cloud topic (default: the only one)");
  app.add_option("--imu-out", o.imu_out, "DDS topic for the IMU")->capture_default_str();
  app.add_option("--points-out", o.points_out, "DDS topic for the clouds")->capture_default_str();
  app.add_option("--labels-topic", o.labels_topic, "daemon labels topic (flow control)")
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--rate", o.rate, "x real time; 0: as fast as the daemon keeps up")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--livox-type", o.livox_type,
                 "DDS type of a Livox CustomMsg topic: livox_ros_driver2 or livox_interfaces "
                 "(default: livox_ros_driver2 for livox_ros_driver2 bags, else livox_interfaces)");
  bool fast = false;
  app.add_flag("--fast", fast, "flow-controlled: same as --rate 0");
  app.add_option("--window", o.window, "flow control: scans in flight")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--imu-lead", o.imu_lead, "flow control: s of IMU ahead of the clouds")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--ack-timeout", o.ack_timeout, "s to wait for one acknowledgement")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--start", o.start, "s into the bag")->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o.duration, "s to replay (default: to the end)");
  app.add_option("--wait", o.wait_for_subscribers, "s to wait for the daemon to match")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  bool best_effort = false, quiet = false;
  app.add_flag("--best-effort", best_effort, "BEST_EFFORT writers, like a sensor driver");
  app.add_flag("--quiet,-q", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  if (fast) o.rate = 0;
  o.reliable = !best_effort;
  o.progress = !quiet && isatty(2);
  o.log = &std::cerr;
  try {
    const stlio::replay::ReplayCounts c = stlio::replay::replayBag(o);
    std::cerr << "stlio-replay: published " << c.clouds << " clouds and " << c.imu
              << " IMU samples in " << c.wall_seconds << " s";
    if (o.rate <= 0)
      std::cerr << "; " << c.acknowledged << " acknowledged, " << c.ack_timeouts << " timeouts";
    std::cerr << '\n';
    return c.ack_timeouts > 0 ? 3 : 0;
  } catch (const std::exception& e) {
    std::cerr << "stlio-replay: error: " << e.what() << '\n';
    return 1;
  }
}
