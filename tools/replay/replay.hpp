#pragma once
// stlio-replay's work: a ROS 1 bag's IMU and point clouds published on DDS with the ROS 2 types.
//  - paced: at `rate` x real time (bag receive times), IMU and clouds interleaved as recorded;
//  - flow-controlled (rate 0): as fast as the daemon keeps up. At most `window` scans are in
//    flight: a scan is acknowledged by the daemon's labels message for it (published for every
//    accepted scan, also while initialising, when there is no odometry yet). The IMU runs
//    `imu_lead` seconds of bag time ahead of the clouds so that the daemon never waits for the
//    IMU that covers a scan. The result does not depend on timing: the estimator processes a
//    scan once IMU covers it, whatever the interleaving.
#include <cstdint>
#include <ostream>
#include <string>

namespace stlio::replay {

struct ReplayOptions {
  std::string bag;
  std::string imu_topic, points_topic;  // bag topics; empty: the only one of each kind
  std::string imu_out = "rt/imu", points_out = "rt/points";
  std::string labels_topic = "rt/stlio/labels";  // the acknowledgements in flow control
  std::string livox_type;  // Livox CustomMsg: livox_ros_driver2 / livox_interfaces; empty: auto
  uint32_t domain = 0;
  bool reliable = true;              // RELIABLE writers (BEST_EFFORT readers match them too)
  double rate = 1.0;                 // x real time; 0: flow-controlled
  int window = 2;                    // flow control: scans in flight
  double imu_lead = 0.5;             // flow control: s of IMU published ahead of the clouds
  double ack_timeout = 10;           // s without an acknowledgement before giving up on one
  double start = 0;                  // s after the bag's first message
  double duration = -1;              // s; < 0: to the end
  double wait_for_subscribers = 10;  // s to wait for the daemon's readers before starting
  bool progress = false;
  std::ostream* log = nullptr;
};

struct ReplayCounts {
  uint64_t imu = 0, clouds = 0, acknowledged = 0, ack_timeouts = 0;
  double wall_seconds = 0;
};

// Throws std::runtime_error (bag, topic or DDS problems) naming the cause.
ReplayCounts replayBag(const ReplayOptions& options);

}  // namespace stlio::replay
