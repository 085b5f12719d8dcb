#pragma once
// Latencies of one status period, reduced to p50 / p99 / max (nearest rank) when it ends.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "stlio/dds/stlio_messages.hpp"

namespace stlio::daemon {

class LatencyWindow {
 public:
  explicit LatencyWindow(std::string stage) : stage_(std::move(stage)) {}
  void add(double ms) { samples_.push_back(ms); }
  // The period's figures (zeros when no scan came), and a fresh period.
  dds::StageLatency take() {
    dds::StageLatency out;
    out.stage = stage_;
    if (!samples_.empty()) {
      std::sort(samples_.begin(), samples_.end());
      out.p50_ms = rank(0.50);
      out.p99_ms = rank(0.99);
      out.max_ms = samples_.back();
    }
    samples_.clear();
    return out;
  }

 private:
  double rank(double p) const {
    const size_t n = samples_.size();
    const size_t r = static_cast<size_t>(std::ceil(p * static_cast<double>(n)));
    return samples_[std::min(n, std::max<size_t>(r, 1)) - 1];
  }
  std::string stage_;
  std::vector<double> samples_;
};

}  // namespace stlio::daemon
