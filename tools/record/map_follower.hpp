#pragma once
// A subscriber's copy of the daemon's static map, from snapshots and deltas arriving in any
// order: deltas are applied in version order; a gap (deltas lost, or a late join) waits for a
// snapshot at or past it, after which the buffered newer deltas continue from there.
#include <cstdint>
#include <map>

#include "stlio/core/static_map.hpp"

namespace stlio::record {

class MapFollower {
 public:
  void addDelta(const MapDelta& delta);
  void addSnapshot(const MapSnapshot& snapshot);
  // True once the copy is complete at version(): from version 1, or from a snapshot on.
  bool synchronised() const { return synchronised_; }
  uint64_t version() const { return replica_.version(); }
  MapSnapshot snapshot() const { return replica_.snapshot(); }
  size_t pendingDeltas() const { return pending_.size(); }
  uint64_t snapshotsUsed() const { return snapshots_used_; }

 private:
  void applyPending();
  StaticMapReplica replica_;
  std::map<uint64_t, MapDelta> pending_;  // by version, not yet applicable
  bool synchronised_ = false;
  uint64_t snapshots_used_ = 0;
};

}  // namespace stlio::record
