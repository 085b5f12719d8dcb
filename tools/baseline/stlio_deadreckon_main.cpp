// stlio-deadreckon: IMU-only dead reckoning of a recording, the baseline every estimator must
// beat. Initialises gravity and gyro bias from the stationary start, then integrates.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "stlio/core/imu.hpp"
#include "stlio/core/imu_init.hpp"
#include "stlio/core/imu_propagation.hpp"
#include "stlio/io/bag.hpp"
#include "stlio/io/imu_convert.hpp"
#include "stlio/io/tum.hpp"

int main(int argc, char** argv) {
  CLI::App app{"stlio-deadreckon: IMU-only dead reckoning of a ROS 1 bag (baseline), TUM output"};
  std::string bag_path, out_path, topic, unit = "m/s^2";
  double init_window = 1.0;
  app.add_option("BAG", bag_path, "input ROS 1 bag")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "output TUM trajectory (body pose at every IMU sample)")
      ->required();
  app.add_option("--imu-topic", topic, "IMU topic (default: the bag's only sensor_msgs/Imu topic)");
  app.add_option("--accel-unit", unit, "accelerometer unit of the recording: m/s^2 or g")
      ->check(CLI::IsMember({"m/s^2", "g"}));
  app.add_option("--init-window", init_window, "s of the stationary start used to initialise")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    stlio::io::BagReader bag(bag_path);
    if (topic.empty()) {
      for (const auto& t : bag.topics()) {
        if (t.datatype != "sensor_msgs/Imu") continue;
        if (!topic.empty())
          throw std::runtime_error("several IMU topics (" + topic + ", " + t.name +
                                   "): choose one with --imu-topic");
        topic = t.name;
      }
      if (topic.empty()) throw std::runtime_error("no sensor_msgs/Imu topic in " + bag_path);
    }
    // Raw samples (recording's unit) feed the unit check; SI samples the integration.
    const auto accel_unit = unit == "g" ? stlio::AccelUnit::kStandardGravity
                                        : stlio::AccelUnit::kMetersPerSecondSquared;
    std::vector<stlio::ImuSample> raw, samples;
    stlio::io::BagHandlers handlers;
    handlers.imu = [&](const std::string&, int64_t, const stlio::io::ImuMessage& m) {
      raw.push_back(stlio::io::toImuSample(m, stlio::AccelUnit::kMetersPerSecondSquared));
      samples.push_back(stlio::io::toImuSample(m, accel_unit));
    };
    bag.read({topic}, handlers);
    const stlio::AccelUnitCheck check = stlio::checkAccelUnits(raw, accel_unit);
    if (!check.consistent)
      std::fprintf(stderr, "stlio-deadreckon: warning: %s\n", check.message.c_str());

    stlio::ImuInitOptions init_options;
    init_options.window = init_window;
    const stlio::ImuInit init = stlio::initializeImu(samples, init_options);
    if (!init.ok) throw std::runtime_error("IMU initialisation failed: " + init.message);
    if (!init.stationary)
      std::fprintf(stderr, "stlio-deadreckon: warning: %s\n", init.message.c_str());

    // The filter's own propagation, without measurements: what the estimator does between scans.
    stlio::FilterState state;
    state.time = samples.front().time;
    state.rotation = init.world_R_body;
    state.gyro_bias = init.gyro_bias;
    state.gravity = Eigen::Vector3d(0, 0, -init.accel_scale * stlio::kStandardGravity);
    std::vector<stlio::io::StampedPose> poses;
    auto record = [&] {
      stlio::io::StampedPose p;
      p.time = state.time;
      p.position = state.position;
      p.orientation = Eigen::Quaterniond(state.rotation).normalized();
      poses.push_back(p);
    };
    record();
    for (size_t k = 0; k + 1 < samples.size(); ++k) {
      stlio::propagate(state, samples[k], samples[k + 1], stlio::ImuNoise{}, samples[k + 1].time);
      record();
    }
    stlio::io::writeTum(out_path, poses);
    std::printf("stlio-deadreckon: %zu IMU samples on %s, %s start -> %s\n", samples.size(),
                topic.c_str(), init.stationary ? "stationary" : "moving", out_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stlio-deadreckon: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
