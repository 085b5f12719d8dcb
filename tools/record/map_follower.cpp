#include "map_follower.hpp"

namespace stlio::record {

void MapFollower::addDelta(const MapDelta& delta) {
  if (synchronised_ && delta.version <= replica_.version()) return;  // already in
  pending_[delta.version] = delta;
  applyPending();
}

void MapFollower::addSnapshot(const MapSnapshot& snapshot) {
  // Only a snapshot that gets us further than the deltas can.
  if (synchronised_ &&
      (snapshot.version <= replica_.version() || pending_.count(replica_.version() + 1) > 0))
    return;
  replica_.reset(snapshot);
  synchronised_ = true;
  ++snapshots_used_;
  pending_.erase(pending_.begin(), pending_.upper_bound(snapshot.version));
  applyPending();
}

void MapFollower::applyPending() {
  // Version 1 is the first delta of the map: a subscriber from the start needs no snapshot.
  if (!synchronised_ && !pending_.empty() && pending_.begin()->first == 1) synchronised_ = true;
  if (!synchronised_) return;
  while (!pending_.empty() && pending_.begin()->first == replica_.version() + 1) {
    replica_.apply(pending_.begin()->second);
    pending_.erase(pending_.begin());
  }
}

}  // namespace stlio::record
