#pragma once
// Counter-based random numbers: a value is a pure function of (seed, stream, index), so rays can
// be cast on any number of threads in any order and still give bit-identical output.
#include <cmath>
#include <cstdint>

namespace stlio::sim {

inline uint64_t mix64(uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class CounterRng {
 public:
  CounterRng(uint64_t seed, uint64_t stream) : key_(mix64(seed ^ mix64(stream))) {}
  // Uniform in (0, 1), never exactly 0 so that log() below is safe.
  double uniform(uint64_t index, uint64_t lane = 0) const {
    const uint64_t bits = mix64(key_ ^ mix64(index * 4 + lane));
    return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  double gaussian(uint64_t index) const {  // Box-Muller on lanes 0 and 1
    const double u1 = uniform(index, 0), u2 = uniform(index, 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  uint64_t key_;
};

// Stream ids: one per purpose, so adding a consumer never shifts another's numbers.
enum RngStream : uint64_t {
  kStreamScene = 1,
  kStreamRangeNoise = 2,
  kStreamDropout = 3,
  kStreamImuGyro = 4,
  kStreamImuAccel = 5,
  kStreamImuGyroBias = 6,
  kStreamImuAccelBias = 7,
  kStreamPattern = 8,
  kStreamObjects = 9,
  kStreamIntensity = 10,
};

}  // namespace stlio::sim
