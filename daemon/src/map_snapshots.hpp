#pragma once
// The daemon's copy of the static map, kept up to date from its own deltas on a thread of its
// own, which also publishes the snapshots: building a snapshot of a large map takes 100+ ms, which
// must not hold up the per-scan outputs. The publish thread hands each delta over through a
// bounded SPSC queue (a full queue makes it wait: a delta is never lost, or the map would break).
//
// A snapshot goes out when a new snapshot reader has matched (a late joiner gets the map at
// once, whatever the period), and every `period` s of scan time while any reader is matched (one
// that lost deltas recovers). With no reader none is built: a snapshot and its serialised
// sample are each the size of the map, and sending it costs the estimator's cores a few ms.
//
// The copy itself is held only while snapshot readers are about (it is nearly the size of the
// estimator's map: 40 MB after 30 min of a street walk): when one matches, the copy is asked of
// the estimator (copyRequests(), served as a MapCopy in order with the scans) and then follows
// the deltas; `period` s of scan time after the last reader left it is dropped. The estimator's
// final copy (at the end of the run) is the map of the state file.
#include <readerwriterqueue/readerwriterqueue.h>

#include <atomic>
#include <optional>
#include <string>
#include <thread>

#include "stlio/core/static_map.hpp"
#include "stlio/daemon/pipeline.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/stlio_messages.hpp"

namespace stlio::daemon {

class MapSnapshots {
 public:
  // Publishes snapshots on `writer`: on a new match, and every `period` s of scan time (the
  // deltas' pose times) while a reader is matched. The allocator's free pages go back to the
  // kernel after each snapshot or drop and every `release_period` s of scan time (0: never
  // otherwise).
  MapSnapshots(dds::Writer<dds::MapSnapshotMessage>& writer, double period, double release_period);
  ~MapSnapshots();  // stop()
  MapSnapshots(const MapSnapshots&) = delete;
  MapSnapshots& operator=(const MapSnapshots&) = delete;

  // Publish thread only. `pose_time`: the scan's, which paces the snapshots.
  void add(const dds::MapDeltaMessage& delta, double pose_time);
  void addCopy(MapCopy&& copy);
  // Raised (any thread may read it) each time the copy is wanted and not held.
  uint64_t copyRequests() const { return copy_requests_.load(std::memory_order_acquire); }
  // Applies what is queued and joins the thread; then map() is safe to read: the final copy
  // (the deltas applied after it), else the copy held, else an empty map.
  void stop();
  MapSnapshot map() const;
  // Set when the deltas did not chain (a core bug): snapshots stop rather than lie.
  std::string problem() const;
  uint64_t snapshotsPublished() const { return published_.load(std::memory_order_relaxed); }
  // The copy's heap (StaticMapReplica::memoryBytes) as of the last delta applied; 0 unheld.
  uint64_t replicaBytes() const { return replica_bytes_.load(std::memory_order_relaxed); }

 private:
  struct Item {
    dds::MapDeltaMessage delta;
    double pose_time = 0;
    std::optional<MapCopy> copy;  // set: this item is a copy, not a delta
  };
  void loop();
  void apply(Item& item);
  void applyCopy(MapCopy& copy);
  void drop();  // the copy, when no reader is left
  // A snapshot if a reader joined or one is due, and the allocator's free pages handed back.
  void serve(double pose_time);

  dds::Writer<dds::MapSnapshotMessage>& writer_;
  double period_, release_period_;
  moodycamel::BlockingReaderWriterQueue<Item> queue_{256};
  std::atomic<bool> stopping_{false};
  // Map thread only until stop(). `held`: replica_ follows the deltas; `requested`: a copy is
  // asked for and not come yet.
  StaticMapReplica replica_;
  bool held_ = false, requested_ = false, deltas_seen_ = false, fresh_copy_ = false;
  std::string problem_;  // written once, before broken_ is set (release)
  std::atomic<bool> broken_{false};
  std::atomic<uint64_t> copy_requests_{0};
  double last_snapshot_time_ = -1e300, last_trim_time_ = -1e300, last_reader_time_ = -1e300;
  io::Header last_header_;     // of the last delta applied, for the snapshots
  double last_pose_time_ = 0;  // of the last delta applied
  uint32_t matches_seen_ = 0;  // the writer's total matches at the last check
  std::atomic<uint64_t> published_{0}, replica_bytes_{0};
  std::thread thread_;
};

}  // namespace stlio::daemon
