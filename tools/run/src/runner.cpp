#include "stlio/run/runner.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "stlio/io/bag.hpp"
#include "stlio/io/imu_convert.hpp"
#include "stlio/io/tum.hpp"
#include "stlio/run/accel_unit_watch.hpp"
#include "stlio/run/benchmark_frames.hpp"
#include "stlio/run/input_checks.hpp"
#include "stlio/run/label_cloud.hpp"
#include "stlio/run/output_folder.hpp"
#include "stlio/run/progress_bar.hpp"
#include "stlio/run/scan_outputs.hpp"
#include "stlio/run/scan_processor.hpp"
#include "stlio/run/topic_selection.hpp"

namespace stlio::run {
namespace {

// The state of one run while the bag streams through it.
class Session {
 public:
  Session(const RunOptions& options, RunSummary& summary, OutputFolder& folder, uint64_t messages,
          ScanProcessor::Source source, std::optional<PoseTrack> poses = {})
      : options_(options),
        summary_(summary),
        processor_(summary.config.lio, source, std::move(poses)),
        outputs_(folder, summary.config.output, summary),
        accel_(summary.config.input.accel_unit, summary.config.lio.init.window),
        progress_(options.progress ? stderr : nullptr, messages),
        issue_log_([this](const std::string& line) { print("warning: " + line); }),
        imu_checks_(summary.config.input.limits, summary.config.lio.health.max_imu_gap,
                    summary.config.input.accel_unit, issue_log_),
        cloud_checks_(summary.config.input.limits, issue_log_) {}

  io::BagHandlers handlers() {
    io::BagHandlers h;
    h.imu = [this](const std::string&, int64_t, const io::ImuMessage& m) { onImu(m); };
    h.cloud = [this](const std::string&, int64_t, const io::PointCloud2Message& m) {
      onScan(m.header.stamp_ns, inputPointCount(m), labelCloudFrom(m), [&](io::DecodeStats& st) {
        return io::decodePointCloud2(m, summary_.config.input.decode, &st);
      });
    };
    h.livox = [this](const std::string&, int64_t, const io::LivoxCustomMessage& m) {
      onScan(m.header.stamp_ns, inputPointCount(m), labelCloudFrom(m),
             [&](io::DecodeStats& st) { return io::decodeLivoxCustom(m, &st); });
    };
    return h;
  }

  // Ends the bar's line also when the bag turns out unreadable half way.
  ~Session() { progress_.finish(); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void finish() {
    progress_.finish();
    for (const ScanResult& r : processor_.flush()) onResult(r);
    outputs_.finish();
    outputs_.writeStaticMap(processor_.staticMap());
    summary_.memory = processor_.memory();
    if (auto check = accel_.finish()) onAccelCheck(*check);
    for (const std::string& line : issue_log_.finish()) warn("input issues: " + line);
    summary_.input_issues = issue_log_.seen();
    for (const std::string& p : outputs_.problems()) warn(p);
  }

  // A benchmark frame: its pose is the VIEWPOINT (the sensor's), moved to the body frame.
  void onFrame(BenchmarkFrame frame) {
    ++summary_.scans_in;
    outputs_.addInput(std::move(frame.label_cloud), true);
    processor_.addFrame(frame.scan,
                        frame.world_T_sensor * summary_.config.lio.body_T_lidar.inverse());
    drain();
  }

 private:
  void warn(const std::string& text) {
    summary_.warnings.push_back(text);
    print("warning: " + text);
  }
  void note(const std::string& text) {
    if (!options_.quiet) print(text);
  }
  void print(const std::string& text) {
    if (options_.log == nullptr) return;
    progress_.interrupt();
    *options_.log << "stlio-run: " << text << '\n';
  }

  void onImu(const io::ImuMessage& m) {
    ++summary_.imu_samples;
    if (!imu_checks_.admit(m)) {  // the daemon's checks (input_checks.hpp): same outputs
      ++summary_.imu_rejected;
      drain();
      return;
    }
    if (auto check = accel_.add(io::toImuSample(m, AccelUnit::kMetersPerSecondSquared)))
      onAccelCheck(*check);
    processor_.addImu(io::toImuSample(m, summary_.config.input.accel_unit));
    drain();
  }

  template <class Decode>
  void onScan(int64_t stamp_ns, uint64_t points, io::PointCloud2Message label_cloud,
              const Decode& decode) {
    ++summary_.scans_in;
    std::optional<Refusal> refused =
        cloud_checks_.beforeDecode(stamp_ns, points, imu_checks_.newest());
    if (!refused) {
      try {
        io::DecodeStats stats;
        Scan scan = decode(stats);
        cloud_checks_.decoded(stamp_ns, scan, stats);
        outputs_.addInput(std::move(label_cloud), true);
        processor_.addScan(std::move(scan));
      } catch (const io::DecodeError& e) {
        ++summary_.decode_errors;
        refused = cloud_checks_.malformed(stamp_ns, e.what());
      }
    }
    if (refused) {
      ++summary_.scans_rejected;
      outputs_.addInput(std::move(label_cloud), false);
    }
    drain();
  }

  void drain() {
    for (const ScanResult& r : processor_.takeReady()) onResult(r);
    ++messages_done_;
    progress_.update(messages_done_, summary_.scans_in);
  }

  void onResult(const ScanResult& r) {
    if (r.has_pose && !initialised_) {
      initialised_ = true;
      // A message here is the initialisation's fallback (e.g. no stationary start): a warning.
      const std::string what = "initialised at the scan stamped " + formatStamp(r.header_stamp_ns);
      if (r.message.empty()) {
        note(what);
      } else {
        warn(what + ": " + r.message);
      }
    }
    outputs_.addResult(r);
  }

  void onAccelCheck(const AccelUnitCheck& check) {
    summary_.accel_check = check;
    if (!check.consistent)
      warn(check.message + " (config key input.imu_accel_unit is " +
           accelUnitName(summary_.config.input.accel_unit) + ")");
  }

  const RunOptions& options_;
  RunSummary& summary_;
  ScanProcessor processor_;
  ScanOutputs outputs_;
  AccelUnitWatch accel_;
  ProgressBar progress_;
  InputIssueLog issue_log_;  // before the checks, which report to it
  ImuChecks imu_checks_;
  CloudChecks cloud_checks_;
  uint64_t messages_done_ = 0;
  bool initialised_ = false;
};

std::string failureOf(const RunSummary& s) {
  if (s.scans_in == 0) return "no point clouds on " + s.topics.points;
  if (s.scans_with_pose == 0 && !s.poses_file.empty())
    return "the poses of " + s.poses_file + " cover none of the " + std::to_string(s.scans_in) +
           " scans" + (s.last_message.empty() ? std::string() : ": " + s.last_message);
  if (s.scans_with_pose == 0) {
    if (s.decode_errors == s.scans_in)
      return "none of the " + std::to_string(s.scans_in) + " point clouds could be decoded";
    return "the estimator never produced a pose (still " + std::string(toString(s.final_state)) +
           " after " + std::to_string(s.scans_processed) + " scans; is there a stationary start " +
           "and IMU data covering the scans?)" +
           (s.last_message.empty() ? std::string() : ": " + s.last_message);
  }
  return {};
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw OutputError("cannot write '" + path + "'");
}

PoseTrack loadPoses(const std::string& path) {
  std::vector<StampedBodyPose> poses;
  try {
    for (const io::StampedPose& p : io::readTum(path)) {
      StampedBodyPose& b = poses.emplace_back();
      b.time = p.time;
      b.world_T_body.linear() = p.orientation.normalized().toRotationMatrix();
      b.world_T_body.translation() = p.position;
    }
    return PoseTrack(std::move(poses));
  } catch (const std::exception& e) {
    throw RunError("--poses " + path + ": " + e.what());
  }
}

void finishSummary(RunSummary& summary, OutputFolder& folder,
                   std::chrono::steady_clock::time_point start) {
  summary.error = failureOf(summary);
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeText(folder.partPath("summary.json"), summaryJson(summary));
  folder.commit();
}

RunSummary runFrames(const RunOptions& options, RunSummary summary,
                     std::chrono::steady_clock::time_point start) {
  if (!options.poses_path.empty())
    throw RunError("--poses is for bags: benchmark frames carry their poses (VIEWPOINT)");
  std::vector<std::string> frames;
  try {
    frames = listBenchmarkFrames(options.bag);
  } catch (const std::runtime_error& e) {
    throw RunError(e.what());
  }
  summary.input_kind = "benchmark_frames";
  summary.topics.points = options.bag;
  OutputFolder folder(options.out_dir);
  {
    Session session(options, summary, folder, frames.size(), ScanProcessor::Source::kFramePoses);
    for (size_t i = 0; i < frames.size(); ++i) {
      try {
        session.onFrame(readBenchmarkFrame(frames[i], i, options.frame_period));
      } catch (const std::runtime_error& e) {
        throw RunError(e.what());  // a broken frame: the sequence cannot be trusted
      }
    }
    session.finish();
  }
  finishSummary(summary, folder, start);
  return summary;
}

}  // namespace

RunSummary runBag(const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunSummary summary;
  summary.bag = options.bag;
  summary.config_path = options.config_path;
  summary.config = loadRunConfig(options.config_path);
  if (!options.dynamic_mode.empty())
    summary.config.lio.dynamic.mode = parseDynamicMode(options.dynamic_mode, "--dynamic-mode");
  summary.poses_file = options.poses_path;
  if (!(options.frame_period > 0)) throw RunError("--frame-period must be positive");

  std::error_code ec;
  if (std::filesystem::is_directory(options.bag, ec)) return runFrames(options, summary, start);
  if (!std::filesystem::is_regular_file(options.bag, ec))
    throw RunError("no such bag file or frame folder: '" + options.bag + "'");
  std::optional<PoseTrack> poses;
  if (!options.poses_path.empty()) poses = loadPoses(options.poses_path);
  const io::BagReader bag(options.bag);
  const InputConfig& in = summary.config.input;
  summary.topics = selectTopics(
      bag.topics(), options.imu_topic.empty() ? in.imu_topic : options.imu_topic,
      options.points_topic.empty() ? in.points_topic : options.points_topic, !poses.has_value());
  // With given poses the IMU is not used (only counted and its unit checked when there is one).
  if (!poses && summary.topics.imu_messages == 0)
    throw RunError("the IMU topic " + summary.topics.imu + " has no messages");

  OutputFolder folder(options.out_dir);
  {
    Session session(options, summary, folder,
                    summary.topics.imu_messages + summary.topics.points_messages,
                    poses ? ScanProcessor::Source::kGivenPoses : ScanProcessor::Source::kEstimator,
                    std::move(poses));
    std::vector<std::string> read_topics{summary.topics.points};
    if (!summary.topics.imu.empty()) read_topics.push_back(summary.topics.imu);
    bag.read(read_topics, session.handlers());
    session.finish();
  }
  finishSummary(summary, folder, start);
  return summary;
}

}  // namespace stlio::run
