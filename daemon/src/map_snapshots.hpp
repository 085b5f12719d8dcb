#pragma once
// The daemon's copy of the static map, rebuilt from its own deltas on a thread of its own, which
// also publishes the periodic snapshots: building a snapshot of a large map takes 100+ ms, which
// must not hold up the per-scan outputs. The publish thread hands each delta over through a
// bounded SPSC queue (a full queue makes it wait: a delta is never lost, or the map would break).
#include <readerwriterqueue/readerwriterqueue.h>

#include <atomic>
#include <string>
#include <thread>

#include "stlio/core/static_map.hpp"
#include "stlio/dds/endpoint.hpp"
#include "stlio/dds/stlio_messages.hpp"

namespace stlio::daemon {

class MapSnapshots {
 public:
  // Publishes a snapshot on `writer` every `period` s of scan time (the deltas' pose times).
  MapSnapshots(dds::Writer<dds::MapSnapshotMessage>& writer, double period);
  ~MapSnapshots();  // stop()
  MapSnapshots(const MapSnapshots&) = delete;
  MapSnapshots& operator=(const MapSnapshots&) = delete;

  // Publish thread only. `pose_time`: the scan's, which paces the snapshots.
  void add(const dds::MapDeltaMessage& delta, double pose_time);
  // Applies what is queued and joins the thread; then map() is safe to read.
  void stop();
  MapSnapshot map() const;
  // Set when the deltas did not chain (a core bug): snapshots stop rather than lie.
  std::string problem() const;

 private:
  struct Item {
    dds::MapDeltaMessage delta;
    double pose_time = 0;
  };
  void loop();
  void apply(Item& item);

  dds::Writer<dds::MapSnapshotMessage>& writer_;
  double period_;
  moodycamel::BlockingReaderWriterQueue<Item> queue_{256};
  std::atomic<bool> stopping_{false};
  StaticMapReplica replica_;  // map thread only until stop()
  std::string problem_;       // written once, before broken_ is set (release)
  std::atomic<bool> broken_{false};
  double last_snapshot_time_ = -1e300;
  std::thread thread_;
};

}  // namespace stlio::daemon
