#include "stlio/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "stlio/io/bag.hpp"
#include "stlio/io/pcd.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/sim/sweep.hpp"
#include "stlio/sim/sweep_format.hpp"

namespace stlio::sim {
namespace {

namespace fs = std::filesystem;

io::ImuMessage imuMessage(const ImuSample& s, const ImuSpec& spec, int64_t stamp_ns,
                          const std::string& frame) {
  io::ImuMessage m;
  m.header.stamp_ns = stamp_ns;
  m.header.frame_id = frame;
  m.orientation_covariance[0] = -1;  // ROS convention: no orientation estimate
  m.angular_velocity = s.angular_velocity;
  m.linear_acceleration =
      spec.in_g ? s.linear_acceleration / kStandardGravity : s.linear_acceleration;
  const double gv = spec.gyro_noise_density * spec.gyro_noise_density * spec.rate;
  const double av = spec.accel_noise_density * spec.accel_noise_density * spec.rate;
  for (int i = 0; i < 3; ++i) {
    m.angular_velocity_covariance[4 * i] = gv;
    m.linear_acceleration_covariance[4 * i] = av;
  }
  return m;
}

io::StampedPose stamped(double t_abs, const Eigen::Isometry3d& pose) {
  io::StampedPose p;
  p.time = t_abs;
  p.position = pose.translation();
  p.orientation = Eigen::Quaterniond(pose.linear()).normalized();
  return p;
}

// Simulates sweeps [first, first + count) on `threads` workers; each sweep is independent.
std::vector<SimulatedSweep> simulateBatch(const Scenario& sc, const World& world,
                                          const Trajectory& traj, uint64_t first, uint64_t count,
                                          int threads) {
  std::vector<SimulatedSweep> out(count);
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w) {
    pool.emplace_back([&, w] {
      for (uint64_t i = w; i < count; i += threads)
        out[i] = simulateSweep(world, traj, sc.sensor, sc.seed, first + i);
    });
  }
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace

SimSummary runSimulation(const Scenario& sc, const SimOptions& options,
                         const std::function<void(double)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const fs::path out(options.out_dir);
  fs::create_directories(out);
  if (options.benchmark_frames) fs::create_directories(out / "pcd");
  if (!options.scenario_text.empty()) std::ofstream(out / "scenario.yaml") << options.scenario_text;

  const Trajectory traj(sc.trajectory, sc.duration);
  const World world(sc.ground, sc.statics, sc.objects);
  const double t0 = sc.start_ns * 1e-9;
  SimSummary summary;
  summary.path_length = traj.pathLength();

  // IMU first: it is sequential (bias random walk) and cheap.
  std::vector<ImuTruth> truths;
  const std::vector<ImuSample> imu = simulateImu(traj, sc.imu, sc.seed, &truths);
  summary.imu_samples = imu.size();
  std::vector<io::StampedPose> gt;
  {
    std::ofstream bias(out / "gt_imu_bias.csv");
    bias << "# t bg_x bg_y bg_z ba_x ba_y ba_z (rad/s, m/s^2)\n";
    bias.precision(17);
    for (size_t k = 0; k < imu.size(); ++k) {
      bias << t0 + imu[k].time << ' ' << truths[k].gyro_bias.transpose() << ' '
           << truths[k].accel_bias.transpose() << '\n';
      gt.push_back(stamped(t0 + imu[k].time, traj.pose(imu[k].time)));
    }
  }

  io::BagWriter data((out / "data.bag").string());
  io::BagWriter labels((out / "gt_labels.bag").string());
  std::vector<io::PcdPoint> gt_cloud;
  size_t next_imu = 0;
  auto imu_stamp = [&](size_t k) {
    return sc.start_ns + static_cast<int64_t>(std::llround(imu[k].time * 1e9));
  };

  const auto scans = static_cast<uint64_t>(std::floor(sc.duration * sc.sensor.rate + 1e-9));
  const uint64_t batch = 4 * std::max(1, options.threads);
  for (uint64_t first = 0; first < scans; first += batch) {
    const auto sweeps =
        simulateBatch(sc, world, traj, first, std::min(batch, scans - first), options.threads);
    for (const SimulatedSweep& sweep : sweeps) {
      const int64_t start_ns =
          sc.start_ns + static_cast<int64_t>(std::llround(sweep.index * 1e9 / sc.sensor.rate));
      const int64_t receive_ns =
          sc.start_ns +
          static_cast<int64_t>(std::llround((sweep.index + 1) * 1e9 / sc.sensor.rate));
      while (next_imu < imu.size() && imu_stamp(next_imu) <= receive_ns) {
        data.write(sc.sensor.imu_topic, imu_stamp(next_imu),
                   imuMessage(imu[next_imu], sc.imu, imu_stamp(next_imu), sc.sensor.frame_id));
        ++next_imu;
      }
      const SweepMessages msgs = formatSweep(sc.sensor, sweep, start_ns);
      if (msgs.cloud) data.write(sc.sensor.points_topic, receive_ns, *msgs.cloud);
      if (msgs.livox)
        data.write(sc.sensor.points_topic, receive_ns, *msgs.livox,
                   sc.sensor.format == CloudFormat::kLivoxCustomV2 ? io::LivoxDriver::kV2
                                                                   : io::LivoxDriver::kV1);
      labels.write("/gt/labels", receive_ns, msgs.labels);

      // Statistics, the pose at the scan's last point, the benchmark frame.
      std::vector<io::PcdPoint> frame;
      double last_time = -1;
      for (uint32_t index : msgs.published) {
        const RayReturn& r = sweep.rays[index];
        ++summary.published_points;
        if (!r.returned) continue;
        ++summary.returned_points;
        summary.dynamic_points += r.object_id != 0;
        last_time = std::max(last_time, r.firing.time);
        if (options.benchmark_frames) {
          const Eigen::Vector3f w = r.world_point.cast<float>();
          frame.push_back({w.x(), w.y(), w.z(), r.intensity});
          gt_cloud.push_back({w.x(), w.y(), w.z(), r.object_id ? 1.0f : 0.0f});
        }
      }
      summary.rays += sweep.rays.size();
      if (last_time >= 0) {
        // Relative times go through the cloud's own rounding (ns or float32 s) in the decoder;
        // the pose is taken at the exact firing time, which differs by < 10 ns.
        gt.push_back(stamped(start_ns * 1e-9 + last_time, traj.pose(sweep.start_time + last_time)));
      }
      if (options.benchmark_frames) {
        const Eigen::Isometry3d viewpoint =
            traj.pose(sweep.start_time + std::max(0.0, last_time)) * sc.sensor.body_T_lidar;
        char name[32];
        std::snprintf(name, sizeof(name), "%06llu.pcd",
                      static_cast<unsigned long long>(sweep.index));
        io::writePcd((out / "pcd" / name).string(), frame, viewpoint.translation(),
                     Eigen::Quaterniond(viewpoint.linear()));
      }
      ++summary.scans;
      if (progress) progress(double(summary.scans) / scans);
    }
  }
  while (next_imu < imu.size()) {
    data.write(sc.sensor.imu_topic, imu_stamp(next_imu),
               imuMessage(imu[next_imu], sc.imu, imu_stamp(next_imu), sc.sensor.frame_id));
    ++next_imu;
  }
  data.close();
  labels.close();
  if (options.benchmark_frames) {
    io::writePcd((out / "gt_cloud.pcd").string(), gt_cloud, Eigen::Vector3d::Zero(),
                 Eigen::Quaterniond::Identity());
  }
  std::stable_sort(gt.begin(), gt.end(), [](const io::StampedPose& a, const io::StampedPose& b) {
    return a.time < b.time;
  });
  io::writeTum((out / "gt.tum").string(), gt);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::ofstream(out / "sim_summary.json") << summaryJson(sc, summary) << '\n';
  return summary;
}

std::string summaryJson(const Scenario& sc, const SimSummary& s) {
  std::ostringstream j;
  j.precision(6);
  j << "{\"scenario\":\"" << sc.name << "\",\"sensor\":\"" << sc.sensor.name
    << "\",\"duration_s\":" << sc.duration << ",\"scans\":" << s.scans
    << ",\"imu_samples\":" << s.imu_samples << ",\"points_per_scan\":" << s.pointsPerScan()
    << ",\"returns_per_scan\":" << (s.scans ? double(s.returned_points) / s.scans : 0)
    << ",\"dynamic_share\":" << s.dynamicShare() << ",\"moving_objects\":" << sc.objects.size()
    << ",\"static_primitives\":" << sc.statics.size() << ",\"path_length_m\":" << s.path_length
    << ",\"generation_s\":" << s.seconds << "}";
  return j.str();
}

}  // namespace stlio::sim
