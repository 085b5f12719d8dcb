#pragma once
// A program started in the background (no shell) for the DDS end-to-end tests, its stdout and
// stderr in files; the destructor kills it if the test did not wait for it.
#include <sys/types.h>

#include <string>
#include <vector>

namespace stlio::test {

class BackgroundProcess {
 public:
  // `environment`: "NAME=value" entries that replace or add to this process's environment.
  BackgroundProcess(const std::vector<std::string>& argv, const std::string& log_path,
                    const std::vector<std::string>& environment = {});
  ~BackgroundProcess();
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  void signal(int sig);
  // Exit code, 128 + signal when killed, -1 when it did not end within timeout_s (then killed).
  int wait(double timeout_s = 60);
  bool running();
  std::string log() const;

 private:
  pid_t pid_ = -1;
  std::string log_path_;
  int status_ = -1;
  bool reaped_ = false;
};

}  // namespace stlio::test
