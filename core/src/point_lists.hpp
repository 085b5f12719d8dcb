#pragma once
// Many short lists of points (a static-map region's, in the order they were added) in one pool:
// each node holds a point and the index of the next, and a cleared list's nodes go to a free
// list that later appends reuse, so the pool never outgrows the most points held at once (and
// is given back whole when the last list is cleared).
//
// Hand-written because the obvious std::vector per list costs more than the points it holds
// here: a region keeps 4 to 5 points on average (a float point is 12 bytes), and a vector adds
// a 24-byte header, a 16-byte heap block and its growth slack. A node is 16 bytes. The pool is a
// std::deque, which grows by fixed blocks: no doubling that briefly holds the old and the new
// array, and no capacity left unused.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>

namespace stlio {

class PointLists {
 public:
  static constexpr uint32_t kEnd = UINT32_MAX;
  struct List {
    uint32_t head = kEnd, tail = kEnd;
    bool empty() const { return head == kEnd; }
  };

  void append(List& list, const Eigen::Vector3f& p) {
    uint32_t node;
    if (free_ != kEnd) {
      node = free_;
      free_ = nodes_[node].next;
      nodes_[node] = Node{p, kEnd};
    } else {
      node = static_cast<uint32_t>(nodes_.size());
      nodes_.push_back(Node{p, kEnd});
    }
    if (list.empty())
      list.head = node;
    else
      nodes_[list.tail].next = node;
    list.tail = node;
    ++live_;
  }

  // Gives the list's nodes back to the pool; returns how many points it held.
  size_t clear(List& list) {
    if (list.empty()) return 0;
    size_t count = 0;
    for (uint32_t n = list.head; n != kEnd; n = nodes_[n].next) ++count;
    nodes_[list.tail].next = free_;
    free_ = list.head;
    list = List{};
    live_ -= count;
    if (live_ == 0) reset();
    return count;
  }

  // visit(point) in the order the points were appended.
  template <class Visit>
  void forEach(const List& list, Visit&& visit) const {
    for (uint32_t n = list.head; n != kEnd; n = nodes_[n].next) visit(nodes_[n].point);
  }

  // Drops every list at once (their List handles become stale).
  void reset() {
    std::deque<Node>().swap(nodes_);
    free_ = kEnd;
    live_ = 0;
  }

  // Heap held: libstdc++'s deque blocks of 512 bytes and its array of block pointers.
  size_t memoryBytes() const {
    constexpr size_t kBlock = 512, kPerBlock = kBlock / sizeof(Node);
    const size_t blocks = (nodes_.size() + kPerBlock - 1) / kPerBlock;
    return blocks * (kBlock + kHeapBlockOverhead + sizeof(void*));
  }

 private:
  static constexpr size_t kHeapBlockOverhead = 16;  // glibc's bookkeeping per block
  struct Node {
    Eigen::Vector3f point;
    uint32_t next;
  };
  static_assert(sizeof(Node) == 16, "PointLists: a node should be a point and an index");
  std::deque<Node> nodes_;
  uint32_t free_ = kEnd;
  size_t live_ = 0;  // nodes in some list
};

}  // namespace stlio
