#pragma once
// Forward propagation of the IEKF state and covariance through IMU samples, recording the motion
// of every interval so that each point of a sweep can be moved to the sweep's end.
#include <vector>

#include "stlio/core/filter_state.hpp"
#include "stlio/core/imu.hpp"

namespace stlio {

struct ImuNoise {                 // continuous-time densities
  double gyro = 1e-3;             // rad/s/sqrt(Hz)
  double accel = 1e-2;            // m/s^2/sqrt(Hz)
  double gyro_bias_walk = 1e-4;   // rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-3;  // m/s^3/sqrt(Hz)
};

// The motion over one propagation interval starting at `time`: constant body rate and constant
// world acceleration, enough to place any instant of the interval.
struct MotionSegment {
  double time = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body frame, bias-corrected
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();      // world frame, gravity included
};

// Advances `state` from state.time to `a.time + dt` with the mean of the two samples' readings,
// where a and b bracket the interval; dt = b.time - a.time unless `until` is earlier.
// Returns the segment that was integrated.
MotionSegment propagate(FilterState& state, const ImuSample& a, const ImuSample& b,
                        const ImuNoise& noise, double until);

// Pose of the body at time t within (or slightly outside) the segment.
void poseAt(const MotionSegment& segment, double t, Eigen::Matrix3d* rotation,
            Eigen::Vector3d* position);

}  // namespace stlio
