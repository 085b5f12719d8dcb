#pragma once
// The run's output folder. Every file is written under a temporary name (NAME.part) and renamed
// to NAME only by commit(), after all of them are complete: an interrupted run never leaves a
// half-written file under a final name (a previous run's complete files stay until replaced).
#include <stdexcept>
#include <string>
#include <vector>

namespace stlio::run {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFolder {
 public:
  // Creates `dir` (and parents) when missing and checks that files can be created in it; throws
  // OutputError naming the folder and the cause.
  explicit OutputFolder(const std::string& dir);
  ~OutputFolder();  // removes the .part files of an uncommitted run
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // The temporary path to write `name` to; the name is remembered for commit().
  std::string partPath(const std::string& name);
  std::string finalPath(const std::string& name) const;
  // Renames every .part file to its final name, in the order partPath() was asked.
  void commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

}  // namespace stlio::run
