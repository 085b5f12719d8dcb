#include "map_snapshots.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "process_memory.hpp"
#include "stlio/dds/dds_error.hpp"

namespace stlio::daemon {
namespace {
constexpr int kSnapshotNice = 10;
}  // namespace

MapSnapshots::MapSnapshots(dds::Writer<dds::MapSnapshotMessage>& writer, double period,
                           double release_period)
    : writer_(writer),
      period_(period),
      release_period_(release_period),
      thread_([this] { loop(); }) {}

MapSnapshots::~MapSnapshots() { stop(); }

void MapSnapshots::add(const dds::MapDeltaMessage& delta, double pose_time) {
  Item item{delta, pose_time, std::nullopt};
  while (!queue_.try_enqueue(std::move(item))) std::this_thread::yield();
}

void MapSnapshots::addCopy(MapCopy&& copy) {
  Item item{{}, 0, std::move(copy)};
  while (!queue_.try_enqueue(std::move(item))) std::this_thread::yield();
}

void MapSnapshots::loop() {
  // A snapshot of a large map takes 100+ ms of one core: at nice 10 it takes what the estimator
  // leaves, instead of halving the cores of the scan that arrives meanwhile. (Linux: the nice
  // value of one thread, by its id; lowering priority needs no privilege.)
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kSnapshotNice);
  Item item;
  for (;;) {
    if (queue_.wait_dequeue_timed(item, 100000)) {
      apply(item);
    } else if (stopping_) {
      break;
    } else if (deltas_seen_ && !broken_.load(std::memory_order_relaxed)) {
      serve(last_pose_time_);  // no scans come: a reader that joins now still gets the map
    }
  }
  while (queue_.try_dequeue(item)) apply(item);
}

void MapSnapshots::apply(Item& item) {
  // The final copy is the state file's map, whatever became of the copy held.
  const bool final = item.copy && item.copy->final;
  if (broken_.load(std::memory_order_relaxed) && !final) return;
  if (item.copy) {
    applyCopy(*item.copy);
    return;
  }
  last_header_ = item.delta.header;
  last_pose_time_ = item.pose_time;
  deltas_seen_ = true;
  // A copy may hold deltas that were still on their way: those are in it already.
  if (held_ && item.delta.delta.version > replica_.version()) {
    try {
      replica_.apply(item.delta.delta);
    } catch (const std::exception& e) {  // a version gap (a core bug), or out of memory
      problem_ = std::string("static map deltas do not chain: ") + e.what();
      broken_.store(true, std::memory_order_release);
      return;
    }
    replica_bytes_.store(replica_.memoryBytes(), std::memory_order_relaxed);
  }
  serve(item.pose_time);
}

void MapSnapshots::applyCopy(MapCopy& copy) {
  if (held_ && copy.map.version <= replica_.version()) return;  // nothing new in it
  try {
    replica_.reset(copy.map);
  } catch (const std::exception& e) {                // a core bug, or out of memory
    if (!broken_.load(std::memory_order_relaxed)) {  // problem_ is written once
      problem_ = std::string("static map copy refused: ") + e.what();
      broken_.store(true, std::memory_order_release);
    }
    return;
  }
  copy.map = MapSnapshot{};  // its memory goes now, not when the queue's slot is reused
  held_ = true;
  requested_ = false;
  replica_bytes_.store(replica_.memoryBytes(), std::memory_order_relaxed);
  if (copy.final) return;  // the run ends: stop() comes
  fresh_copy_ = true;      // the readers waiting for it get a snapshot of it at once
  if (deltas_seen_) serve(last_pose_time_);
}

void MapSnapshots::drop() {
  replica_ = StaticMapReplica();
  held_ = false;
  replica_bytes_.store(0, std::memory_order_relaxed);
}

void MapSnapshots::serve(double pose_time) {
  const dds::Writer<dds::MapSnapshotMessage>::Matches matches = writer_.matches();
  const bool joined =
      matches.total > matches_seen_ || (fresh_copy_ && held_ && matches.current > 0);
  matches_seen_ = matches.total;
  fresh_copy_ = false;
  if (matches.current > 0) last_reader_time_ = pose_time;
  const bool due = pose_time - last_snapshot_time_ >= period_;
  bool trim = false;  // now, whatever the period
  if (!held_) {
    if ((joined || matches.current > 0) && !requested_) {
      requested_ = true;  // the snapshot follows when the copy comes
      copy_requests_.fetch_add(1, std::memory_order_release);
    }
  } else if (matches.current == 0 && pose_time - last_reader_time_ >= period_) {
    drop();  // nobody has wanted the map for a while
    trim = true;
  } else if (joined || (due && matches.current > 0)) {
    last_snapshot_time_ = pose_time;
    try {
      dds::MapSnapshotMessage snap;
      snap.header = last_header_;
      snap.snapshot = replica_.snapshot();
      writer_.write(snap);
      published_.fetch_add(1, std::memory_order_relaxed);
    } catch (const std::exception&) {
      // A slow late joiner (or no memory for the copy): the next snapshot comes a period later.
    }
    trim = true;
  }
  if (!trim && (!(release_period_ > 0) || pose_time - last_trim_time_ < release_period_)) return;
  // A snapshot and its serialised sample (each the size of the map) or the dropped copy are
  // gone, and the allocator keeps what the per-scan buffers freed: hand the free pages back, on
  // this low-priority thread, after each snapshot or drop and at least every release_period_.
  last_trim_time_ = pose_time;
  releaseFreeMemory();
}

void MapSnapshots::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  thread_.join();
}

MapSnapshot MapSnapshots::map() const { return replica_.snapshot(); }

std::string MapSnapshots::problem() const {
  return broken_.load(std::memory_order_acquire) ? problem_ : std::string();
}

}  // namespace stlio::daemon
