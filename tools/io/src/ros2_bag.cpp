#include "stlio/io/ros2_bag.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "ros2_storage.hpp"

namespace fs = std::filesystem;

namespace stlio::io {
namespace {

bool hasExtension(const fs::path& p, const char* ext) { return p.extension() == ext; }

// Natural order: runs of digits compare as numbers, so bag_2 comes before bag_10.
bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      const std::string na = a.substr(i, ei - i), nb = b.substr(j, ej - j);
      const size_t za = na.find_first_not_of('0'), zb = nb.find_first_not_of('0');
      const std::string ta = za == std::string::npos ? "" : na.substr(za);
      const std::string tb = zb == std::string::npos ? "" : nb.substr(zb);
      if (ta.size() != tb.size()) return ta.size() < tb.size();
      if (ta != tb) return ta < tb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// A rosbag2 folder: its .mcap / .db3 files in natural name order (rosbag2 numbers split files
// _0, _1, ... _10).
std::vector<fs::path> storageFiles(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file() && (hasExtension(e.path(), ".mcap") || hasExtension(e.path(), ".db3")))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return naturalLess(a.filename().string(), b.filename().string());
  });
  return files;
}

}  // namespace

bool isRos2Bag(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) return fs::exists(p / "metadata.yaml", ec);
  return hasExtension(p, ".mcap") || hasExtension(p, ".db3");
}

Ros2BagReader::Ros2BagReader(const std::string& path) {
  std::error_code ec;
  std::vector<fs::path> files;
  if (fs::is_directory(path, ec)) {
    files = storageFiles(path);
    if (files.empty())
      throw Ros2BagError("'" + path + "' holds no .mcap or .db3 file (is it a rosbag2 folder?)");
  } else if (fs::is_regular_file(path, ec)) {
    files.push_back(path);
  } else {
    throw Ros2BagError("no such ROS 2 bag: '" + path + "'");
  }
  for (const fs::path& f : files) {
    if (hasExtension(f, ".mcap"))
      files_.push_back(openMcap(f.string()));
    else if (hasExtension(f, ".db3"))
      files_.push_back(openDb3(f.string()));
    else
      throw Ros2BagError("'" + f.string() + "' is neither .mcap nor .db3");
  }
}

Ros2BagReader::~Ros2BagReader() = default;

std::vector<Ros2Topic> Ros2BagReader::topics() const {
  std::map<std::string, Ros2Topic> merged;
  for (const auto& f : files_) {
    for (const Ros2Topic& t : f->topics()) {
      Ros2Topic& m = merged[t.name];
      if (m.name.empty()) {
        m = t;
      } else {
        m.message_count += t.message_count;
      }
    }
  }
  std::vector<Ros2Topic> out;
  for (auto& [name, t] : merged) out.push_back(t);
  return out;
}

void Ros2BagReader::read(const std::vector<std::string>& topics,
                         const std::function<void(const Ros2Message&)>& fn) const {
  for (const auto& f : files_) f->read(topics, fn);
}

}  // namespace stlio::io
