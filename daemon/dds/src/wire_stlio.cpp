// stlio's own types (idl/stlio_msgs.idl).
#include <vector>

#include "wire.hpp"

namespace stlio::dds {
namespace {

// ScanFacts' numeric members, the same names on both sides.
#define STLIO_SCAN_FACTS_NUMBERS(X)                                                                \
  X(pose_time)                                                                                     \
  X(propagate_ms)                                                                                  \
  X(undistort_ms)                                                                                  \
  X(downsample_ms)                                                                                 \
  X(stability_ms)                                                                                  \
  X(registration_ms) X(map_update_ms) X(mapping_ms) X(total_ms) X(decode_ms) X(latency_ms)         \
      X(downsampled_points) X(matched_points) X(iterations) X(degeneracy_rotation)                 \
          X(degeneracy_position) X(condition_rotation) X(condition_position) X(stable) X(unstable) \
              X(unreliable) X(searches) X(fits) X(clusters) X(dynamic_clusters)                    \
                  X(false_positive_clusters) X(small_clusters) X(outlier_clusters) X(noise_points) \
                      X(grown_points) X(long_term_points) X(map_points)

// Eigen's float vectors and the IDL's Point3f_ have the same layout: three packed floats.
static_assert(sizeof(Eigen::Vector3f) == sizeof(stlio_msgs_msg_dds__Point3f_));
static_assert(sizeof(RegionKey) == sizeof(stlio_msgs_msg_dds__VoxelKey_));

std::vector<Eigen::Vector3f> pointsFromDds(const dds_sequence_stlio_msgs_msg_dds__Point3f_& s) {
  std::vector<Eigen::Vector3f> out(s._length);
  for (uint32_t i = 0; i < s._length; ++i)
    out[i] = {s._buffer[i].x, s._buffer[i].y, s._buffer[i].z};
  return out;
}

dds_sequence_stlio_msgs_msg_dds__Point3f_ pointsToDds(const std::vector<Eigen::Vector3f>& points) {
  return borrowed<dds_sequence_stlio_msgs_msg_dds__Point3f_>(
      reinterpret_cast<const stlio_msgs_msg_dds__Point3f_*>(points.data()), points.size());
}

}  // namespace

// --- ScanLabels
const dds_topic_descriptor_t* Wire<ScanLabelsMessage>::descriptor() {
  return &stlio_msgs_msg_dds__ScanLabels__desc;
}

ScanLabelsMessage Wire<ScanLabelsMessage>::fromDds(const Sample& s) {
  ScanLabelsMessage m;
  m.header = headerFromDds(s.header);
  m.scan_index = s.scan_index;
  m.state = static_cast<TrackingState>(s.state);
  m.has_pose = s.has_pose;
  m.labels.assign(s.labels._buffer, s.labels._buffer + s.labels._length);
#define STLIO_FROM(name) m.facts.name = s.facts.name;
  STLIO_SCAN_FACTS_NUMBERS(STLIO_FROM)
#undef STLIO_FROM
  m.facts.message = fromCString(s.facts.message);
  return m;
}

dds_return_t Wire<ScanLabelsMessage>::withSample(const ScanLabelsMessage& m, const SampleUse& use) {
  Sample s{};
  s.header = headerToDds(m.header);
  s.scan_index = m.scan_index;
  s.state = static_cast<uint8_t>(m.state);
  s.has_pose = m.has_pose;
  s.labels = borrowed<dds_sequence_octet>(m.labels.data(), m.labels.size());
#define STLIO_TO(name) s.facts.name = m.facts.name;
  STLIO_SCAN_FACTS_NUMBERS(STLIO_TO)
#undef STLIO_TO
  s.facts.message = cString(m.facts.message);
  return use(&s);
}

// --- MapDelta
const dds_topic_descriptor_t* Wire<MapDeltaMessage>::descriptor() {
  return &stlio_msgs_msg_dds__MapDelta__desc;
}

MapDeltaMessage Wire<MapDeltaMessage>::fromDds(const Sample& s) {
  MapDeltaMessage m;
  m.header = headerFromDds(s.header);
  m.delta.version = s.version;
  m.delta.resolution = s.resolution;
  m.delta.removal_voxel = s.removal_voxel;
  m.delta.removed.resize(s.removed._length);
  for (uint32_t i = 0; i < s.removed._length; ++i)
    m.delta.removed[i] = {s.removed._buffer[i].x, s.removed._buffer[i].y, s.removed._buffer[i].z};
  m.delta.added = pointsFromDds(s.added);
  return m;
}

dds_return_t Wire<MapDeltaMessage>::withSample(const MapDeltaMessage& m, const SampleUse& use) {
  Sample s{};
  s.header = headerToDds(m.header);
  s.version = m.delta.version;
  s.resolution = m.delta.resolution;
  s.removal_voxel = m.delta.removal_voxel;
  s.removed = borrowed<dds_sequence_stlio_msgs_msg_dds__VoxelKey_>(
      reinterpret_cast<const stlio_msgs_msg_dds__VoxelKey_*>(m.delta.removed.data()),
      m.delta.removed.size());
  s.added = pointsToDds(m.delta.added);
  return use(&s);
}

// --- MapSnapshot
const dds_topic_descriptor_t* Wire<MapSnapshotMessage>::descriptor() {
  return &stlio_msgs_msg_dds__MapSnapshot__desc;
}

MapSnapshotMessage Wire<MapSnapshotMessage>::fromDds(const Sample& s) {
  MapSnapshotMessage m;
  m.header = headerFromDds(s.header);
  m.snapshot.version = s.version;
  m.snapshot.resolution = s.resolution;
  m.snapshot.removal_voxel = s.removal_voxel;
  const float* xyz = s.points_xyz._buffer;
  m.snapshot.points.resize(s.points_xyz._length / 3);
  for (size_t i = 0; i < m.snapshot.points.size(); ++i)
    m.snapshot.points[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  return m;
}

dds_return_t Wire<MapSnapshotMessage>::withSample(const MapSnapshotMessage& m,
                                                  const SampleUse& use) {
  Sample s{};
  s.header = headerToDds(m.header);
  s.version = m.snapshot.version;
  s.resolution = m.snapshot.resolution;
  s.removal_voxel = m.snapshot.removal_voxel;
  s.points_xyz = borrowed<dds_sequence_float>(
      reinterpret_cast<const float*>(m.snapshot.points.data()), 3 * m.snapshot.points.size());
  return use(&s);
}

// --- Status
const dds_topic_descriptor_t* Wire<StatusMessage>::descriptor() {
  return &stlio_msgs_msg_dds__Status__desc;
}

#define STLIO_STATUS_NUMBERS(X)                                                           \
  X(uptime_s)                                                                             \
  X(imu_rate_hz)                                                                          \
  X(points_rate_hz)                                                                       \
  X(odometry_rate_hz)                                                                     \
  X(imu_received) X(scans_received) X(scans_processed) X(scans_dropped) X(scans_rejected) \
      X(imu_rejected) X(queue_overflows) X(condition_rotation) X(condition_position)      \
          X(map_version) X(map_points)

StatusMessage Wire<StatusMessage>::fromDds(const Sample& s) {
  StatusMessage m;
  m.header = headerFromDds(s.header);
  m.state = fromCString(s.state);
  m.message = fromCString(s.message);
#define STLIO_FROM(name) m.name = s.name;
  STLIO_STATUS_NUMBERS(STLIO_FROM)
#undef STLIO_FROM
  for (uint32_t i = 0; i < s.latency._length; ++i) {
    const auto& l = s.latency._buffer[i];
    m.latency.push_back({fromCString(l.stage), l.p50_ms, l.p99_ms, l.max_ms});
  }
  for (uint32_t i = 0; i < s.queues._length; ++i) {
    const auto& q = s.queues._buffer[i];
    m.queues.push_back({fromCString(q.queue), q.depth, q.capacity});
  }
  for (uint32_t i = 0; i < s.input_issues._length; ++i) {
    const auto& q = s.input_issues._buffer[i];
    m.input_issues.push_back({fromCString(q.issue), q.count});
  }
  for (uint32_t i = 0; i < s.memory._length; ++i) {
    const auto& u = s.memory._buffer[i];
    m.memory.push_back({fromCString(u.component), u.bytes});
  }
  return m;
}

dds_return_t Wire<StatusMessage>::withSample(const StatusMessage& m, const SampleUse& use) {
  std::vector<stlio_msgs_msg_dds__StageLatency_> latency;
  for (const StageLatency& l : m.latency)
    latency.push_back({cString(l.stage), l.p50_ms, l.p99_ms, l.max_ms});
  std::vector<stlio_msgs_msg_dds__QueueDepth_> queues;
  for (const QueueDepth& q : m.queues) queues.push_back({cString(q.queue), q.depth, q.capacity});
  std::vector<stlio_msgs_msg_dds__InputIssue_> issues;
  for (const InputIssueCount& i : m.input_issues) issues.push_back({cString(i.issue), i.count});
  std::vector<stlio_msgs_msg_dds__MemoryUse_> memory;
  for (const MemoryUse& u : m.memory) memory.push_back({cString(u.component), u.bytes});
  Sample s{};
  s.header = headerToDds(m.header);
  s.state = cString(m.state);
  s.message = cString(m.message);
#define STLIO_TO(name) s.name = m.name;
  STLIO_STATUS_NUMBERS(STLIO_TO)
#undef STLIO_TO
  s.latency =
      borrowed<dds_sequence_stlio_msgs_msg_dds__StageLatency_>(latency.data(), latency.size());
  s.queues = borrowed<dds_sequence_stlio_msgs_msg_dds__QueueDepth_>(queues.data(), queues.size());
  s.input_issues =
      borrowed<dds_sequence_stlio_msgs_msg_dds__InputIssue_>(issues.data(), issues.size());
  s.memory = borrowed<dds_sequence_stlio_msgs_msg_dds__MemoryUse_>(memory.data(), memory.size());
  return use(&s);
}

}  // namespace stlio::dds
