#include "map_snapshots.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "process_memory.hpp"
#include "stlio/dds/dds_error.hpp"

namespace stlio::daemon {
namespace {
constexpr int kSnapshotNice = 10;
constexpr double kTrimPeriod = 5.0;  // s of scan time between malloc_trim calls at the most
}  // namespace

MapSnapshots::MapSnapshots(dds::Writer<dds::MapSnapshotMessage>& writer, double period)
    : writer_(writer), period_(period), thread_([this] { loop(); }) {}

MapSnapshots::~MapSnapshots() { stop(); }

void MapSnapshots::add(const dds::MapDeltaMessage& delta, double pose_time) {
  Item item{delta, pose_time};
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
    } else if (replica_.version() > 0 && !broken_.load(std::memory_order_relaxed)) {
      serve(last_pose_time_);  // no scans come: a reader that joins now still gets the map
    }
  }
  while (queue_.try_dequeue(item)) apply(item);
}

void MapSnapshots::apply(Item& item) {
  if (broken_.load(std::memory_order_relaxed)) return;
  try {
    replica_.apply(item.delta.delta);
  } catch (const std::exception& e) {  // a version gap (a core bug), or out of memory
    problem_ = std::string("static map deltas do not chain: ") + e.what();
    broken_.store(true, std::memory_order_release);
    return;
  }
  replica_bytes_.store(replica_.memoryBytes(), std::memory_order_relaxed);
  last_header_ = item.delta.header;
  last_pose_time_ = item.pose_time;
  serve(item.pose_time);
}

void MapSnapshots::serve(double pose_time) {
  const dds::Writer<dds::MapSnapshotMessage>::Matches matches = writer_.matches();
  const bool joined = matches.total > matches_seen_;
  matches_seen_ = matches.total;
  const bool due = pose_time - last_snapshot_time_ >= period_;
  if (joined || (due && matches.current > 0)) {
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
  } else if (pose_time - last_trim_time_ < kTrimPeriod) {
    return;
  }
  // A snapshot and its serialised sample (each the size of the map) are gone, and the per-scan
  // buffers come and go: hand the free pages back, on this low-priority thread, after each
  // snapshot and at least every kTrimPeriod.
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
