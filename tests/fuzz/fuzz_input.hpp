#pragma once
// Shared by the fuzz targets: the input as a temporary file, for readers that take a path.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace stlio::fuzz {

// A file in /tmp holding the input, named by process so parallel fuzzers (-jobs) do not collide;
// the extension picks the reader. Overwritten by every input, removed at exit.
class InputFile {
 public:
  explicit InputFile(const std::string& extension)
      : path_("/tmp/stlio-fuzz-" + std::to_string(::getpid()) + extension) {}
  ~InputFile() { ::unlink(path_.c_str()); }
  const std::string& write(const uint8_t* data, size_t size) {
    std::ofstream(path_, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace stlio::fuzz
