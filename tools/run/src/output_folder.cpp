#include "stlio/run/output_folder.hpp"

#include <unistd.h>

#include <filesystem>

namespace stlio::run {

namespace fs = std::filesystem;

OutputFolder::OutputFolder(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw OutputError("output folder '" + dir + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output folder '" + dir + "': " + ec.message());
  // access() answers for this process's permissions, which is what matters here.
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError("output folder '" + dir + "' is not writable");
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  for (const std::string& name : names_) {
    std::error_code ec;
    fs::remove(fs::path(dir_) / (name + ".part"), ec);
  }
}

std::string OutputFolder::partPath(const std::string& name) {
  names_.push_back(name);
  return (fs::path(dir_) / (name + ".part")).string();
}

std::string OutputFolder::finalPath(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

void OutputFolder::commit() {
  for (const std::string& name : names_) {
    std::error_code ec;
    fs::rename(fs::path(dir_) / (name + ".part"), fs::path(dir_) / name, ec);
    if (ec)
      throw OutputError("cannot rename '" + name + ".part' in '" + dir_ + "': " + ec.message());
  }
  committed_ = true;
}

}  // namespace stlio::run
