#include "stlio/run/progress_bar.hpp"

#include <algorithm>
#include <string>

namespace stlio::run {

ProgressBar::ProgressBar(std::FILE* out, uint64_t total) : out_(out), total_(total) {}

void ProgressBar::update(uint64_t done, uint64_t scans) {
  if (out_ == nullptr || total_ == 0) return;
  const int percent = static_cast<int>(std::min<uint64_t>(100, done * 100 / total_));
  if (percent == last_percent_) return;
  last_percent_ = percent;
  constexpr int kWidth = 40;
  const int filled = percent * kWidth / 100;
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, ' ');
  std::fprintf(out_, "\r[%s] %3d%%  %llu scans", bar.c_str(), percent,
               static_cast<unsigned long long>(scans));
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (out_ == nullptr || last_percent_ < 0) return;
  std::fputc('\n', out_);
  std::fflush(out_);
  last_percent_ = -1;
}

void ProgressBar::interrupt() {
  if (out_ == nullptr || last_percent_ < 0) return;
  std::fputs("\r\033[K", out_);  // carriage return, erase to end of line
  std::fflush(out_);
  last_percent_ = -1;
}

}  // namespace stlio::run
