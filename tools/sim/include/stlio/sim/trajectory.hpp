#pragma once
// The sensor's ground-truth motion: a uniform cubic B-spline through a path followed at a speed
// profile, plus the bobbing / swaying of a handheld walk. Positions and their first two
// derivatives are analytic, so the IMU sees exactly the motion the LiDAR sees.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace stlio::sim {

enum class MotionKind { kWalk, kVehicle };

struct TrajectorySpec {
  MotionKind kind = MotionKind::kWalk;
  std::vector<Eigen::Vector2d> waypoints;  // world x-y, metres; at least two
  bool loop = true;                        // continue from the last waypoint back to the first
  double speed = 1.4;                      // cruise speed, m/s
  double acceleration = 1.0;               // m/s^2 of the start ramp
  double height = 1.5;                     // body height above the ground plane, m
  double stationary_start = 2.0;           // s at rest before moving
  double knot_spacing = 0.5;               // s between B-spline control points
  // Handheld walk (kind == kWalk): amplitudes of the step-synchronous motion.
  double step_frequency = 1.8;    // steps per second
  double bob_amplitude = 0.03;    // m, vertical, at step frequency
  double sway_amplitude = 0.02;   // m, lateral, at half the step frequency
  double roll_amplitude = 0.03;   // rad, at half the step frequency
  double pitch_amplitude = 0.02;  // rad, at step frequency
  double yaw_amplitude = 0.03;    // rad, at half the step frequency
};

struct KinematicState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();      // body in world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // world frame
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();      // world frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body frame, rad/s
};

class Trajectory {
 public:
  // Builds the spline covering [0, duration] s (times relative to the sequence start).
  Trajectory(const TrajectorySpec& spec, double duration);

  Eigen::Isometry3d pose(double t) const;
  KinematicState state(double t) const;
  double duration() const { return duration_; }
  // Ground-truth path length over [0, duration], metres (numerically integrated).
  double pathLength() const;

 private:
  struct Channels {  // value and derivatives of the smooth channels at one time
    Eigen::Vector3d position, velocity, acceleration;
    double yaw, roll, pitch;
  };
  Channels channels(double t) const;
  Eigen::Matrix3d rotation(const Channels& c) const;

  TrajectorySpec spec_;
  double duration_;
  double move_start_;  // time the ramp starts
  double ramp_time_;
  std::vector<Eigen::Vector4d> control_;  // x, y, z, yaw
};

}  // namespace stlio::sim
