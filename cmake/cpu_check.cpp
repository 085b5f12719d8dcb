// Built into every stlio executable, and compiled for the baseline ISA whatever STLIO_ARCH says:
// a binary built for x86-64-v3 would die of SIGILL on an older CPU with no word of why. This
// runs before any other static initialiser of the program and names what is missing instead.
//
// With STLIO_CPU_PROBE it is a program of its own: CMake runs it at configure time to decide
// whether the building machine can run an x86-64-v3 build (exit 0) or not (exit 1).
#if defined(__x86_64__) && (defined(STLIO_REQUIRE_X86_64_V3) || defined(STLIO_CPU_PROBE))
#include <cstdio>
#include <cstdlib>

namespace {

// The first x86-64-v3 feature this CPU lacks, or nullptr.
const char* missingV3Feature() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx")) return "avx";
  if (!__builtin_cpu_supports("avx2")) return "avx2";
  if (!__builtin_cpu_supports("fma")) return "fma";
  if (!__builtin_cpu_supports("bmi")) return "bmi";
  if (!__builtin_cpu_supports("bmi2")) return "bmi2";
  if (!__builtin_cpu_supports("popcnt")) return "popcnt";
  return nullptr;
}

}  // namespace

#ifdef STLIO_CPU_PROBE
int main() { return missingV3Feature() == nullptr ? 0 : 1; }
#else
__attribute__((constructor(101))) static void stlioRequireX8664V3() {
  if (const char* missing = missingV3Feature()) {
    std::fprintf(stderr,
                 "stlio: this build needs an x86-64-v3 CPU (AVX2, FMA, BMI2), and this CPU has no "
                 "%s. Rebuild with -DSTLIO_ARCH=portable (README, Install on a robot).\n",
                 missing);
    std::_Exit(1);
  }
}
#endif
#endif
