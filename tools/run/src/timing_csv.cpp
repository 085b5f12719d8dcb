#include "stlio/run/timing_csv.hpp"

#include <algorithm>

#include <cinttypes>
#include <cstdio>
#include <stdexcept>

namespace stlio::run {

std::string formatStamp(int64_t stamp_ns) {
  const bool negative = stamp_ns < 0;
  const uint64_t magnitude =
      negative ? uint64_t(0) - static_cast<uint64_t>(stamp_ns) : static_cast<uint64_t>(stamp_ns);
  char text[48];
  std::snprintf(text, sizeof text, "%s%" PRIu64 ".%09" PRIu64, negative ? "-" : "",
                magnitude / 1000000000u, magnitude % 1000000000u);
  return text;
}

TimingCsv::TimingCsv(const std::string& path) : path_(path), out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot create '" + path + "'");
  out_ << kTimingColumns << '\n';
}

void TimingCsv::add(const ScanResult& r, uint32_t input_points) {
  const StageTimes& t = r.times;
  const StaticMappingCounts& m = r.mapping;
  char line[768];
  std::snprintf(line, sizeof line,
                "%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"  // stamp, propagate .. map_update
                "%.4f,%.4f,%.4f,%.4f,%.4f,"          // mapping, its parts, total
                "%u,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%zu,%s\n",
                formatStamp(r.header_stamp_ns).c_str(), t.propagate, t.undistort, t.downsample,
                t.stability, t.registration, t.map_update, t.mapping, t.mapping_parts.labels,
                t.mapping_parts.scc_map, t.mapping_parts.static_map, t.total, input_points,
                r.downsampled_points, r.matched_points, r.iterations, r.degeneracy_rotation,
                r.degeneracy_position, r.condition_rotation, r.condition_position,
                r.stability.stable, r.stability.unstable, r.stability.unreliable,
                r.stability.searches, r.stability.fits, m.clusters, m.dynamic, m.false_positive,
                m.too_small, m.outliers, m.noise_points, m.grown_points, m.long_term_points,
                m.map_points, toString(r.state));
  out_ << line;
}

void TimingCsv::addUnprocessed(int64_t header_stamp_ns, uint32_t input_points, const char* state) {
  // Column by column from the header, so the row cannot drift from it when columns are added.
  std::string line;
  const std::string columns = kTimingColumns;
  size_t start = 0;
  while (start <= columns.size()) {
    const size_t end = std::min(columns.find(',', start), columns.size());
    const std::string name = columns.substr(start, end - start);
    if (!line.empty()) line += ',';
    if (name == "stamp")
      line += formatStamp(header_stamp_ns);
    else if (name == "points")
      line += std::to_string(input_points);
    else if (name == "state")
      line += state;
    else
      line += '0';
    start = end + 1;
  }
  out_ << line << '\n';
}

void TimingCsv::close() {
  out_.close();
  if (!out_) throw std::runtime_error("error while writing '" + path_ + "'");
}

}  // namespace stlio::run
