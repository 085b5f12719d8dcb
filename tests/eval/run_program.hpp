#pragma once
// Runs a program (no shell) with stdout and stderr captured, for the CLI tests.
#include <string>
#include <vector>

namespace stlio::eval::test {

struct ProgramResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// argv[0] is the program path. `path_env`, when not empty, replaces PATH for the child.
// Capture files go to `work_dir`.
ProgramResult runProgram(const std::vector<std::string>& argv, const std::string& work_dir,
                         const std::string& path_env = "");

}  // namespace stlio::eval::test
