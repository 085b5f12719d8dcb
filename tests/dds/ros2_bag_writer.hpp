#pragma once
// The independent ROS 2 tools of tests/fixtures/ros2bag (node + npm packages, see its
// package.json), run from the tests.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "../eval/run_program.hpp"

namespace stlio::test {

// `node tests/fixtures/ros2bag/SCRIPT ARGS...` with output captured in `dir`.
inline eval::test::ProgramResult runRos2Tool(const std::string& script,
                                             const std::vector<std::string>& args,
                                             const std::string& dir) {
  std::vector<std::string> argv = {
      "/usr/bin/node", std::string(STLIO_SOURCE_DIR) + "/tests/fixtures/ros2bag/" + script};
  argv.insert(argv.end(), args.begin(), args.end());
  return eval::test::runProgram(argv, dir);
}

// A ROS 1 bag as DIR/ros2-{none,zstd,lz4}.mcap and DIR/ros2.db3, written by the independent
// writer (@mcap/core, better-sqlite3, CDR by @foxglove/rosmsg2-serialization); returns DIR/ros2.
inline std::string writeRos2Bags(const std::string& dir, const std::string& ros1_bag) {
  const std::string prefix = dir + "/ros2";
  const auto r = runRos2Tool("ros1_to_ros2.js", {ros1_bag, prefix}, dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return prefix;
}

}  // namespace stlio::test
