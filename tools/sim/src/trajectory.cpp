#include "stlio/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stlio::sim {
namespace {

// A polyline parameterised by arc length; heading from its segments.
class Polyline {
 public:
  Polyline(std::vector<Eigen::Vector2d> points, bool closed) : points_(std::move(points)) {
    if (points_.size() < 2) throw std::invalid_argument("trajectory needs at least two waypoints");
    if (closed) points_.push_back(points_.front());
    cumulative_.push_back(0.0);
    for (size_t i = 1; i < points_.size(); ++i) {
      const double len = (points_[i] - points_[i - 1]).norm();
      if (len <= 1e-9)
        throw std::invalid_argument("trajectory has two identical waypoints in a row");
      cumulative_.push_back(cumulative_.back() + len);
    }
    closed_ = closed;
  }
  double length() const { return cumulative_.back(); }
  // Position and heading at arc length s (wrapped when closed, clamped otherwise).
  void at(double s, Eigen::Vector2d* position, double* heading) const {
    if (closed_) {
      s = std::fmod(s, length());
      if (s < 0) s += length();
    } else {
      s = std::clamp(s, 0.0, length());
    }
    size_t i = std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin();
    i = std::clamp<size_t>(i, 1, points_.size() - 1);
    const Eigen::Vector2d d = points_[i] - points_[i - 1];
    const double f = (s - cumulative_[i - 1]) / (cumulative_[i] - cumulative_[i - 1]);
    *position = points_[i - 1] + f * d;
    *heading = std::atan2(d.y(), d.x());
  }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;
  bool closed_ = false;
};

// Arc length travelled after `t` seconds of motion: ramp up at `a` to `v`, cruise, and for an
// open path ramp down to stop exactly at its end.
double travelled(double t, double v, double a, double path_length, bool closed) {
  if (t <= 0) return 0.0;
  const double ramp = v / a;
  const double ramp_dist = 0.5 * a * ramp * ramp;
  auto accelerate = [&](double tt) {
    return tt < ramp ? 0.5 * a * tt * tt : ramp_dist + v * (tt - ramp);
  };
  if (closed || path_length > 2 * ramp_dist) {
    const double s = accelerate(t);
    if (closed) return s;
    const double cruise_end = ramp + (path_length - 2 * ramp_dist) / v;
    if (t <= cruise_end) return s;
    const double td = std::min(t - cruise_end, ramp);
    return path_length - ramp_dist + v * td - 0.5 * a * td * td;
  }
  // Too short to reach cruise speed: accelerate to the midpoint, then brake.
  const double half = std::sqrt(path_length / a);
  if (t <= half) return 0.5 * a * t * t;
  const double td = std::min(t - half, half);
  return 0.5 * path_length + a * half * td - 0.5 * a * td * td;
}

// g(t) = e(t) * A * sin(w t + phase) with its first two time derivatives; e is the envelope.
struct Wave {
  double value, rate, accel;
};
Wave envelopedSine(double e, double de, double dde, double amplitude, double w, double t,
                   double phase) {
  const double s = std::sin(w * t + phase), c = std::cos(w * t + phase);
  const double f = amplitude * s, df = amplitude * w * c, ddf = -amplitude * w * w * s;
  return {e * f, de * f + e * df, dde * f + 2 * de * df + e * ddf};
}

// Quintic smootherstep: C2, 0 before 0 and 1 after 1; returns value and derivatives in x.
void smootherstep(double x, double* v, double* dv, double* ddv) {
  if (x <= 0) {
    *v = *dv = *ddv = 0;
    return;
  }
  if (x >= 1) {
    *v = 1;
    *dv = *ddv = 0;
    return;
  }
  *v = x * x * x * (x * (6 * x - 15) + 10);
  *dv = 30 * x * x * (x - 1) * (x - 1);
  *ddv = 60 * x * (2 * x * x - 3 * x + 1);
}

}  // namespace

Trajectory::Trajectory(const TrajectorySpec& spec, double duration)
    : spec_(spec), duration_(duration) {
  if (spec.speed <= 0 || spec.acceleration <= 0 || spec.knot_spacing <= 0)
    throw std::invalid_argument("trajectory speed, acceleration and knot_spacing must be > 0");
  const Polyline path(spec.waypoints, spec.loop);
  const double dt = spec.knot_spacing;
  // The spline at time t blends control points up to 2 knots ahead: starting the profile two
  // knots late keeps the sensor exactly still for the whole stationary start.
  move_start_ = spec.stationary_start + 2 * dt;
  ramp_time_ = spec.speed / spec.acceleration;
  const int segments = static_cast<int>(std::ceil(duration / dt)) + 2;
  double previous_yaw = 0;
  for (int k = 0; k < segments + 3; ++k) {
    const double tau = (k - 1) * dt;
    Eigen::Vector2d xy;
    double heading;
    path.at(travelled(tau - move_start_, spec.speed, spec.acceleration, path.length(), spec.loop),
            &xy, &heading);
    if (k > 0) {  // unwrap so the spline never turns the long way round
      heading = previous_yaw + std::remainder(heading - previous_yaw, 2 * M_PI);
    }
    previous_yaw = heading;
    control_.emplace_back(xy.x(), xy.y(), spec.height, heading);
  }
}

Trajectory::Channels Trajectory::channels(double t) const {
  const double dt = spec_.knot_spacing;
  const double x = std::max(0.0, t) / dt;
  int i = std::min(static_cast<int>(x), static_cast<int>(control_.size()) - 4);
  const double u = std::clamp(x - i, 0.0, 1.0);
  const double b[4] = {(1 - u) * (1 - u) * (1 - u) / 6, (3 * u * u * u - 6 * u * u + 4) / 6,
                       (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, u * u * u / 6};
  const double db[4] = {-(1 - u) * (1 - u) / 2, (3 * u * u - 4 * u) / 2,
                        (-3 * u * u + 2 * u + 1) / 2, u * u / 2};
  const double ddb[4] = {1 - u, 3 * u - 2, -3 * u + 1, u};
  Eigen::Vector4d p = Eigen::Vector4d::Zero(), v = p, a = p;
  for (int j = 0; j < 4; ++j) {
    p += b[j] * control_[i + j];
    v += db[j] / dt * control_[i + j];
    a += ddb[j] / (dt * dt) * control_[i + j];
  }
  Channels c;
  c.position = p.head<3>();
  c.velocity = v.head<3>();
  c.acceleration = a.head<3>();
  c.yaw = p.w();
  c.roll = c.pitch = 0;
  if (spec_.kind != MotionKind::kWalk) return c;

  // Step motion fades in with the walk so that the stationary start stays exactly still.
  const double envelope_time = ramp_time_ + 2 * dt;
  double e, de, dde;
  smootherstep((t - spec_.stationary_start) / envelope_time, &e, &de, &dde);
  de /= envelope_time;
  dde /= envelope_time * envelope_time;
  const double step = 2 * M_PI * spec_.step_frequency, stride = 0.5 * step;
  const Wave bob = envelopedSine(e, de, dde, spec_.bob_amplitude, step, t, 0.0);
  const Wave sway = envelopedSine(e, de, dde, spec_.sway_amplitude, stride, t, 0.0);
  c.position.z() += bob.value;
  c.velocity.z() += bob.rate;
  c.acceleration.z() += bob.accel;
  // Sway along the left vector L(yaw): d/dt L = -yaw' H, d2/dt2 L = -yaw'' H - yaw'^2 L.
  const double psi = p.w(), dpsi = v.w(), ddpsi = a.w();
  const Eigen::Vector3d left(-std::sin(psi), std::cos(psi), 0),
      ahead(std::cos(psi), std::sin(psi), 0);
  const Eigen::Vector3d dleft = -dpsi * ahead, ddleft = -ddpsi * ahead - dpsi * dpsi * left;
  c.position += sway.value * left;
  c.velocity += sway.rate * left + sway.value * dleft;
  c.acceleration += sway.accel * left + 2 * sway.rate * dleft + sway.value * ddleft;
  c.roll = envelopedSine(e, de, dde, spec_.roll_amplitude, stride, t, 0.3).value;
  c.pitch = envelopedSine(e, de, dde, spec_.pitch_amplitude, step, t, 1.1).value;
  c.yaw += envelopedSine(e, de, dde, spec_.yaw_amplitude, stride, t, 2.0).value;
  return c;
}

Eigen::Matrix3d Trajectory::rotation(const Channels& c) const {
  return (Eigen::AngleAxisd(c.yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(c.pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c.roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d Trajectory::pose(double t) const {
  const Channels c = channels(t);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation(c);
  pose.translation() = c.position;
  return pose;
}

KinematicState Trajectory::state(double t) const {
  const Channels c = channels(t);
  KinematicState s;
  s.pose.linear() = rotation(c);
  s.pose.translation() = c.position;
  s.velocity = c.velocity;
  s.acceleration = c.acceleration;
  // Body rate by a central difference of the rotation: truncation ~h^2 * |w'''| < 1e-8 rad/s for
  // the step motions here, far below any gyro's noise.
  const double h = 1e-5;
  const Eigen::Quaterniond dq(rotation(channels(t - h)).transpose() * rotation(channels(t + h)));
  const double vn = dq.vec().norm();
  if (vn > 1e-15) {
    const double angle = 2 * std::atan2(vn, std::abs(dq.w()));
    s.angular_velocity = (dq.w() < 0 ? -1.0 : 1.0) * dq.vec() / vn * angle / (2 * h);
  }
  return s;
}

double Trajectory::pathLength() const {
  const double step = 1e-3;
  double length = 0;
  for (double t = 0; t < duration_; t += step) {
    const double h = std::min(step, duration_ - t);
    // Simpson's rule on |v|.
    length += h / 6 *
              (channels(t).velocity.norm() + 4 * channels(t + h / 2).velocity.norm() +
               channels(t + h).velocity.norm());
  }
  return length;
}

}  // namespace stlio::sim
