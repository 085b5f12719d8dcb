#pragma once
// A one-line progress bar on a terminal: redrawn only when the whole percent changes, so that a
// long bag costs ~100 writes, and never written when disabled (stderr not a TTY, --quiet).
#include <cstdint>
#include <cstdio>

namespace stlio::run {

class ProgressBar {
 public:
  // total: messages expected (0: no bar). out: where to draw; nullptr disables the bar.
  ProgressBar(std::FILE* out, uint64_t total);
  void update(uint64_t done, uint64_t scans);
  void finish();     // ends the line (only if something was drawn)
  void interrupt();  // clears the line before other output; the next update redraws

 private:
  std::FILE* out_;
  uint64_t total_;
  int last_percent_ = -1;
};

}  // namespace stlio::run
