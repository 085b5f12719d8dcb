#include "stlio/core/posed_mapping.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>

#include "registration_points.hpp"
#include "scan_mapping.hpp"
#include "stage_clock.hpp"
#include "stlio/core/long_term_surface.hpp"
#include "stlio/core/range_mask.hpp"
#include "stlio/core/voxel_downsample.hpp"

namespace stlio {

struct PosedMapping::Impl {
  LioConfig config;
  DynamicDetector detector;
  VoxelDownsampler downsampler;
  StaticMapping mapping;
  // M_v as Lio keeps it (its STABLE and UNRELIABLE points at the given poses), for the
  // long-term test of the map-building stage only: nothing is registered here.
  VoxelMap map;
  bool long_term;

  explicit Impl(const LioConfig& c)
      : config(c),
        detector(c.dynamic),
        mapping(c.mapping),
        map(c.map),
        long_term(c.dynamic.mode != DynamicMode::kOff && c.mapping.consistency.enabled &&
                  c.mapping.consistency.long_term.min_scans > 0) {}

  void insertIntoMap(const std::vector<RegistrationPoint>& reg, const Eigen::Isometry3d& pose) {
    const std::vector<Stability>& st = detector.stability();
    const Eigen::Matrix3d R = pose.linear();
    std::vector<PointWithCov> keep;
    keep.reserve(reg.size());
    for (size_t i = 0; i < reg.size(); ++i) {
      if (!entersLongTermMap(st[i], config.dynamic)) continue;
      keep.push_back({pose * reg[i].body, R * reg[i].body_cov * R.transpose()});
    }
    map.insert(keep);
  }

  ScanResult process(const Scan& scan, const PoseTrack& track) {
    const auto start = Clock::now();
    ScanResult result;
    result.header_stamp_ns = scan.header_stamp_ns;
    result.time = scan.end_time;
    result.labels.assign(scan.input_point_count, kFiltered);
    const std::optional<Eigen::Isometry3d> end_pose = track.at(scan.end_time);
    const std::optional<Eigen::Isometry3d> start_pose = track.at(scan.start_time);
    if (!end_pose || !start_pose) {
      result.message = "the given poses (" + std::to_string(track.begin()) + " .. " +
                       std::to_string(track.end()) + " s) do not cover the scan (" +
                       std::to_string(scan.start_time) + " .. " + std::to_string(scan.end_time) +
                       " s)";
      return result;
    }
    result.state = LioState::kTracking;

    // Each point moved to the body frame at scan end with the pose at its own time.
    auto t0 = Clock::now();
    const Eigen::Isometry3d end_T_world = end_pose->inverse();
    std::vector<Eigen::Vector3d> body(scan.points.size());
    for (size_t i = 0; i < scan.points.size(); ++i) {
      const ScanPoint& p = scan.points[i];
      // Clamped: start + offset may round a few ulps past the end the track was checked for.
      const double t = std::clamp(scan.start_time + p.time, scan.start_time, scan.end_time);
      const Eigen::Isometry3d world_T_body = track.at(t).value_or(*end_pose);
      body[i] =
          end_T_world * (world_T_body * (config.body_T_lidar * Eigen::Vector3d(p.x, p.y, p.z)));
    }
    result.times.undistort = msSince(t0);

    t0 = Clock::now();
    const std::vector<uint8_t> in_range = rangeMask(scan, config.min_range, config.max_range);
    const Downsampled ds = downsampler.run(body, config.downsample_voxel, &in_range);
    result.downsampled_points = static_cast<int>(ds.kept.size());
    result.times.downsample = msSince(t0);

    const bool dynamic = config.dynamic.mode != DynamicMode::kOff;
    if (dynamic) {
      t0 = Clock::now();
      std::vector<Eigen::Vector3d> ds_body(ds.kept.size());
      std::vector<double> times(ds.kept.size());
      for (size_t k = 0; k < ds.kept.size(); ++k) {
        ds_body[k] = body[ds.kept[k]];
        times[k] = scan.start_time + scan.points[ds.kept[k]].time;
      }
      detector.begin(scan.end_time, std::move(ds_body), std::move(times));
      detector.classify(*end_pose);
      result.stability = detector.counts();
      result.times.stability = msSince(t0);
    }
    const std::vector<Stability>* mapping_stability = dynamic ? &detector.stability() : nullptr;
    std::vector<Stability> returned;
    std::vector<RegistrationPoint> reg;
    double long_term_ms = 0;
    int long_term_points = 0;
    if (long_term) {
      t0 = Clock::now();
      reg = registrationPoints(scan, body, ds.kept, config);
      returned = detector.stability();
      long_term_points = returnLongTermSurfaces(map, *end_pose, reg,
                                                config.mapping.consistency.long_term, returned);
      mapping_stability = &returned;
      long_term_ms = msSince(t0);
    }
    // M_t (and M_v) and the map-building stage write disjoint state: concurrently, as in Lio.
    tbb::parallel_invoke(
        [&] {
          if (!dynamic) return;
          const auto t = Clock::now();
          std::vector<Eigen::Vector3d> world(ds.kept.size());
          for (size_t k = 0; k < ds.kept.size(); ++k) world[k] = *end_pose * body[ds.kept[k]];
          detector.commit(world);
          if (long_term) insertIntoMap(reg, *end_pose);
          result.times.map_update = msSince(t);
        },
        [&] {
          mapScan(mapping, scan, *end_pose, body, ds, downsampler, mapping_stability, result);
        });
    result.times.mapping += long_term_ms;
    result.mapping.long_term_points = long_term_points;
    result.has_pose = true;
    result.world_T_body = *end_pose;
    result.pose_cov.setZero();  // given, not estimated
    result.times.total = msSince(start);
    return result;
  }
};

PosedMapping::PosedMapping(const LioConfig& config) : impl_(std::make_unique<Impl>(config)) {}
PosedMapping::~PosedMapping() = default;

ScanResult PosedMapping::process(const Scan& scan, const PoseTrack& track) {
  return impl_->process(scan, track);
}

const StaticMap& PosedMapping::staticMap() const { return impl_->mapping.map(); }

LioMemory PosedMapping::memory() const {
  return memoryOf(impl_->map, impl_->detector, impl_->mapping.map());
}

}  // namespace stlio
