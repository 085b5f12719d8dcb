#pragma once
// The DDS end-to-end cases: a simulated recording, a daemon config on its own domain, and the
// programs' paths.
#include <filesystem>
#include <fstream>
#include <string>

namespace stlio::test {

// A fresh folder for one test case under STLIO_TEST_DATA_DIR.
inline std::string caseDir(const std::string& name) {
  const std::string dir = std::string(STLIO_TEST_DATA_DIR) + "/daemon_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A daemon config for `domain` that reads `sensor` reliably (no loss on a flow-controlled replay)
// and writes its state files to DIR/state. `extra` lines are appended at the top level,
// `dds_extra` lines inside `dds:`.
inline std::string writeDaemonConfig(const std::string& dir, const std::string& sensor, int domain,
                                     const std::string& extra = "",
                                     const std::string& dds_extra = "") {
  const std::string path = dir + "/stliod.yaml";
  std::ofstream out(path);
  out << "sensor: " << sensor << "\n"
      << "dds:\n  domain: " << domain << "\n  input_reliability: reliable\n  input_depth: 1000\n"
      << dds_extra << "state_dir: " << dir << "/state\n"
      << extra;
  return path;
}

}  // namespace stlio::test
