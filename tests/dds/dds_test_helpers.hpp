#pragma once
// Loopback DDS in tests: every case joins its own domain (ctest -j runs cases side by side) and
// CYCLONEDDS_URI is set by CTest (tests/dds/CMakeLists.txt) to config/cyclonedds-loopback.xml.
#include <chrono>
#include <functional>
#include <thread>

namespace stlio::test {

// Polls `done` every 5 ms for up to `seconds`; true when it became true.
inline bool waitUntil(const std::function<bool()>& done, double seconds = 5.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace stlio::test
