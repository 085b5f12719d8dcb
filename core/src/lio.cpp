#include "stlio/core/lio.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>

#include "registration_points.hpp"
#include "scan_mapping.hpp"
#include "stage_clock.hpp"
#include "stlio/core/filter_state.hpp"
#include "stlio/core/iekf_update.hpp"
#include "stlio/core/imu_propagation.hpp"
#include "stlio/core/long_term_surface.hpp"
#include "stlio/core/range_mask.hpp"
#include "stlio/core/undistort.hpp"
#include "stlio/core/voxel_downsample.hpp"

namespace stlio {
namespace {

Matrix18d initialCovariance() {
  Vector18d d;
  d.segment<3>(err::kRot).setConstant(1e-4);
  d.segment<3>(err::kPos).setConstant(1e-6);
  d.segment<3>(err::kVel).setConstant(1e-4);
  d.segment<3>(err::kGyroBias).setConstant(1e-6);
  d.segment<3>(err::kAccelBias).setConstant(1e-3);
  d.segment<3>(err::kGravity).setConstant(1e-6);
  return d.asDiagonal();
}

}  // namespace

const char* toString(LioState state) {
  switch (state) {
    case LioState::kInitialising:
      return "initialising";
    case LioState::kTracking:
      return "tracking";
    case LioState::kDegraded:
      return "degraded";
    case LioState::kLost:
      return "lost";
  }
  return "?";
}

struct Lio::Impl {
  LioConfig config;
  ImuNoise noise;
  VoxelMap map;
  DynamicDetector detector;  // M_t and the 4-D stability classification
  VoxelDownsampler downsampler;
  StaticMapping mapping;  // SCC, M_scc and the static map
  FilterState state;
  FilterState last_good;  // the state after the last scan whose state was finite
  TrackingHealth health;
  bool initialised = false;
  std::deque<ImuSample> imu;  // front: the last sample at or before state.time once initialised
  std::deque<Scan> scans;
  uint64_t ignored_imu = 0;

  explicit Impl(const LioConfig& c)
      : config(c), map(c.map), detector(c.dynamic), mapping(c.mapping), health(c.health) {
    noise.gyro = c.gyro_noise;
    noise.accel = c.accel_noise;
    noise.gyro_bias_walk = c.gyro_bias_walk;
    noise.accel_bias_walk = c.accel_bias_walk;
  }

  bool ready() const {
    if (scans.empty() || imu.empty()) return false;
    double needed = scans.front().end_time;
    if (!initialised) needed = std::max(needed, imu.front().time + config.init.window);
    return imu.back().time >= needed;
  }

  bool initialise(ScanResult& result) {
    std::vector<ImuSample> window;
    for (const ImuSample& s : imu) {
      if (s.time - imu.front().time > config.init.window) break;
      window.push_back(s);
    }
    const ImuInit init = initializeImu(window, config.init);
    if (!init.ok) {
      result.message = "IMU initialisation failed: " + init.message;
      return false;
    }
    state = FilterState{};
    state.time = result.time;  // still at the start: the pose holds for the first scan
    state.rotation = init.world_R_body;
    state.gyro_bias = init.gyro_bias;
    state.gravity = Eigen::Vector3d(0, 0, -kStandardGravity * init.accel_scale);
    state.cov = initialCovariance();
    if (!isFinite(state)) {
      result.message = "IMU initialisation failed: the IMU window gives a non-finite state";
      return false;
    }
    if (!init.stationary) {
      state.cov.block<3, 3>(err::kGyroBias, err::kGyroBias) *= 1e4;  // bias unknown
      state.cov.block<3, 3>(err::kVel, err::kVel) *= 1e4;            // moving at an unknown speed
      result.message = "initialised while moving: " + init.message;
    } else if (std::abs(init.accel_scale - 1.0) > 0.05) {
      result.message = "IMU static magnitude is " + std::to_string(init.accel_scale) +
                       " g: check the accelerometer unit and scale";
    }
    while (imu.size() > 1 && imu[1].time <= state.time) imu.pop_front();
    initialised = true;
    return true;
  }

  // Also gives the longest IMU sample interval crossed, in `imu_gap`.
  std::vector<MotionSegment> propagateTo(double t, double& imu_gap) {
    std::vector<MotionSegment> segments;
    imu_gap = 0;
    while (imu.size() > 1 && imu[1].time <= state.time) imu.pop_front();
    while (imu.size() > 1 && state.time < t) {
      imu_gap = std::max(imu_gap, imu[1].time - imu[0].time);
      segments.push_back(propagate(state, imu[0], imu[1], noise, t));
      if (imu[1].time <= t) imu.pop_front();
    }
    return segments;
  }

  // World points for the map, their covariance including the pose uncertainty.
  std::vector<PointWithCov> worldPoints(const std::vector<RegistrationPoint>& pts) const {
    const Eigen::Matrix3d& R = state.rotation;
    const Eigen::Matrix3d rot_cov = state.cov.block<3, 3>(err::kRot, err::kRot);
    const Eigen::Matrix3d pos_cov = state.cov.block<3, 3>(err::kPos, err::kPos);
    std::vector<PointWithCov> out(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Matrix3d J = -R * skew(pts[i].body);
      out[i].point = R * pts[i].body + state.position;
      out[i].cov = R * pts[i].body_cov * R.transpose() + J * rot_cov * J.transpose() + pos_cov;
    }
    return out;
  }

  // After convergence: the long-term map M_v gets the points fit for it, M_t the whole scan.
  void updateRegistrationMaps(const std::vector<RegistrationPoint>& reg) {
    const std::vector<PointWithCov> world = worldPoints(reg);
    const DynamicConfig& dyn = config.dynamic;
    if (dyn.mode == DynamicMode::kOff) {
      map.insert(world);
      return;
    }
    const std::vector<Stability>& st = detector.stability();
    std::vector<PointWithCov> keep;
    keep.reserve(world.size());
    for (size_t i = 0; i < world.size(); ++i)
      if (entersLongTermMap(st[i], dyn)) keep.push_back(world[i]);
    map.insert(keep);
    std::vector<Eigen::Vector3d> world_points(world.size());
    for (size_t i = 0; i < world.size(); ++i) world_points[i] = world[i].point;
    detector.commit(world_points);
  }

  ScanResult process(const Scan& scan, const Lio::PoseReady& on_pose) {
    const auto start = Clock::now();
    ScanResult result;
    result.header_stamp_ns = scan.header_stamp_ns;
    result.time = scan.end_time;
    result.labels.assign(scan.input_point_count, kFiltered);
    const bool first = !initialised;
    if (first && !initialise(result)) return result;

    auto t0 = Clock::now();
    TrackingHealth::Scan facts;
    facts.start_time = scan.start_time;
    facts.end_time = scan.end_time;
    std::vector<MotionSegment> segments;
    if (!first) segments = propagateTo(scan.end_time, facts.imu_gap);
    if (facts.imu_gap > config.health.max_imu_gap)
      inflateForImuGap(state, facts.imu_gap, config.health);
    // A state the IMU drove to Inf / NaN must not reach the points or the maps.
    if (!isFinite(state)) {
      state = resetToLastGood(last_good, scan.end_time, config.health);
      segments.clear();  // no motion compensation: the IMU of this scan is not trusted
      facts.was_reset = true;
    }
    result.times.propagate = msSince(t0);

    t0 = Clock::now();
    const std::vector<Eigen::Vector3d> body =
        undistortToEnd(scan, segments, state.rotation, state.position, config.body_T_lidar);
    result.times.undistort = msSince(t0);

    t0 = Clock::now();
    const std::vector<uint8_t> in_range = rangeMask(scan, config.min_range, config.max_range);
    const Downsampled ds = downsampler.run(body, config.downsample_voxel, &in_range);
    const std::vector<RegistrationPoint> reg = registrationPoints(scan, body, ds.kept, config);
    result.downsampled_points = static_cast<int>(reg.size());
    result.times.downsample = msSince(t0);

    const DynamicConfig& dyn = config.dynamic;
    const bool dynamic = dyn.mode != DynamicMode::kOff;
    double stability_ms = 0;
    if (dynamic) {
      t0 = Clock::now();
      std::vector<Eigen::Vector3d> reg_body(reg.size());
      std::vector<double> point_times(reg.size());
      for (size_t k = 0; k < reg.size(); ++k) {
        reg_body[k] = reg[k].body;
        point_times[k] = scan.start_time + scan.points[ds.kept[k]].time;
      }
      detector.begin(scan.end_time, std::move(reg_body), std::move(point_times));
      stability_ms += msSince(t0);
    }
    const auto classifyAt = [&](const Eigen::Isometry3d& pose) {
      const auto t = Clock::now();
      detector.classify(pose);
      stability_ms += msSince(t);
    };
    // Which points give residuals: all in mode off; else the stable ones (and the unreliable
    // ones if so configured), re-classified per iteration as the mode says.
    PointSelector selector;
    if (dynamic) {
      selector = [&](int it, const Eigen::Isometry3d& pose, std::vector<uint8_t>& use) {
        const bool joint = dyn.mode == DynamicMode::kJoint;
        if (it == 0 || (joint && (dyn.classify_iterations <= 0 || it < dyn.classify_iterations)))
          classifyAt(pose);
        const std::vector<Stability>& st = detector.stability();
        for (size_t i = 0; i < st.size(); ++i)
          use[i] = st[i] == Stability::kStable ||
                   (st[i] == Stability::kUnreliable && dyn.register_unreliable);
      };
    }

    t0 = Clock::now();
    const double stability_before_registration = stability_ms;
    result.state = LioState::kTracking;
    bool registered = false;
    if (!first && map.voxelCount() > 0) {
      IekfOptions options;
      options.max_iterations = config.max_iterations;
      options.convergence_rotation = config.convergence_rotation;
      options.convergence_translation = config.convergence_translation;
      options.min_matches = config.min_matches;
      options.vehicle = config.vehicle;
      if (!imu.empty()) options.gyro = imu.front().angular_velocity;
      const FilterState prior = state;
      const IekfResult r = iekfUpdate(state, reg, map, options, selector);
      registered = true;
      facts.updated = r.updated;
      if (!isFinite(state)) {
        state = prior;
        facts.updated = false;
        facts.was_reset = true;
      }
      result.iterations = r.iterations;
      result.matched_points = r.matched;
      result.degeneracy_rotation = r.degeneracy_rotation;
      result.degeneracy_position = r.degeneracy_position;
      result.condition_rotation = r.condition_rotation;
      result.condition_position = r.condition_position;
      if (!r.updated) {
        result.state = LioState::kDegraded;
        result.message = "only " + std::to_string(r.matched) + " points matched the map (need " +
                         std::to_string(config.min_matches) + "): IMU-only pose";
      }
    }
    result.times.registration = msSince(t0) - (stability_ms - stability_before_registration);
    last_good = state;
    const TrackingHealth::Report health_report = health.assess(facts);
    if (health_report.verdict == TrackingHealth::Verdict::kLost)
      result.state = LioState::kLost;
    else if (health_report.verdict == TrackingHealth::Verdict::kDegraded)
      result.state = LioState::kDegraded;
    if (!health_report.message.empty())
      result.message += (result.message.empty() ? "" : "; ") + health_report.message;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = state.rotation;
    pose.translation() = state.position;
    result.has_pose = true;
    result.world_T_body = pose;
    result.velocity = state.velocity;
    if (!segments.empty()) result.angular_velocity = segments.back().angular_velocity;
    // The filter's rotation error is about body axes; consumers (ROS) expect world axes.
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
    J.topLeftCorner<3, 3>() = state.rotation;
    result.pose_cov = J * state.cov.topLeftCorner<6, 6>() * J.transpose();
    result.times.stability = stability_ms;
    if (on_pose) on_pose(result);

    // The labels and the map use the classification at the final pose (joint), or the one the
    // registration used (sequential); without a registration, the pose is the prior. Not
    // needed for the pose itself, so after on_pose.
    if (dynamic && (!registered || dyn.mode == DynamicMode::kJoint)) classifyAt(pose);
    result.times.stability = stability_ms;
    if (dynamic) result.stability = detector.counts();

    // The map-building stage's own false-positive test against M_v, before M_v takes this scan.
    // The registration and M_v keep the stability as classified (see long_term_surface.hpp).
    const SpatialConsistencyConfig& scc = config.mapping.consistency;
    const std::vector<Stability>* mapping_stability = dynamic ? &detector.stability() : nullptr;
    std::vector<Stability> returned;
    double long_term_ms = 0;
    int long_term_points = 0;
    if (dynamic && scc.enabled && scc.long_term.min_scans > 0) {
      const auto t = Clock::now();
      returned = detector.stability();
      long_term_points = returnLongTermSurfaces(map, pose, reg, scc.long_term, returned);
      mapping_stability = &returned;
      long_term_ms = msSince(t);
    }
    // M_v and M_t on one side, the labels, SCC and static map on the other: they read the same
    // final pose (the map stage the stability after the ground test) and write disjoint state,
    // so they run concurrently.
    tbb::parallel_invoke(
        [&] {
          const auto t = Clock::now();
          updateRegistrationMaps(reg);
          result.times.map_update = msSince(t);
        },
        [&] { mapScan(mapping, scan, pose, body, ds, downsampler, mapping_stability, result); });
    result.times.mapping += long_term_ms;
    result.mapping.long_term_points = long_term_points;
    result.times.total = msSince(start);
    return result;
  }
};

Lio::Lio(const LioConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Lio::~Lio() = default;

void Lio::addImu(const ImuSample& sample) {
  if (!impl_->imu.empty() && sample.time < impl_->imu.back().time) {
    ++impl_->ignored_imu;
    return;
  }
  impl_->imu.push_back(sample);
}

void Lio::addScan(Scan scan) { impl_->scans.push_back(std::move(scan)); }
bool Lio::ready() const { return impl_->ready(); }
size_t Lio::queuedScans() const { return impl_->scans.size(); }
const VoxelMap& Lio::map() const { return impl_->map; }
const StaticMap& Lio::staticMap() const { return impl_->mapping.map(); }

LioMemory memoryOf(const VoxelMap& long_term_map, const DynamicDetector& detector,
                   const StaticMap& static_map) {
  LioMemory m;
  m.long_term_map = long_term_map.memoryBytes();
  m.temporal_window = detector.memoryBytes();
  m.static_map = static_map.memoryBytes();
  return m;
}

LioMemory Lio::memory() const {
  return memoryOf(impl_->map, impl_->detector, impl_->mapping.map());
}

ScanResult Lio::processNext(const PoseReady& on_pose) {
  Scan scan = std::move(impl_->scans.front());
  impl_->scans.pop_front();
  return impl_->process(scan, on_pose);
}

std::vector<ScanResult> Lio::flush(const PoseReady& on_pose) {
  std::vector<ScanResult> out;
  while (ready()) out.push_back(processNext(on_pose));
  while (!impl_->scans.empty()) {
    const Scan& scan = impl_->scans.front();
    ScanResult r;
    r.header_stamp_ns = scan.header_stamp_ns;
    r.time = scan.end_time;
    r.labels.assign(scan.input_point_count, kFiltered);
    r.message = "no IMU data up to the scan's end: not processed";
    out.push_back(std::move(r));
    impl_->scans.pop_front();
  }
  return out;
}

}  // namespace stlio
