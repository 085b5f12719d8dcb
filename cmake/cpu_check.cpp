// Built into every stlio executable, and compiled for the baseline ISA whatever STLIO_ARCH says:
// a binary built for x86-64-v3 would die of SIGILL on an older CPU with no word of why. This
// runs before any other static initialiser of the program and names what is missing instead.
//
// With STLIO_CPU_PROBE it is a program of its own: CMake runs it at configure time to decide
// whether the building machine can run an x86-64-v3 build (exit 0) or not (exit 1).
#if defined(__x86_64__) && (defined(STLIO_REQUIRE_X86_64_V3) || defined(STLIO_CPU_PROBE))
#include <cpuid.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>

namespace {

// The first feature of x86-64-v3 (which includes v2) this CPU lacks, or nullptr. CPUID bit by
// bit: __builtin_cpu_supports knows only some of these names in clang 14.
const char* missingV3Feature() {
  unsigned a, b, c, d;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return "cpuid leaf 1";
  struct Bit {
    unsigned reg, bit;
    const char* name;
  };
  const unsigned c1 = c;
  for (const Bit& f :
       {Bit{c1, 0, "sse3"}, Bit{c1, 9, "ssse3"}, Bit{c1, 12, "fma"}, Bit{c1, 13, "cx16"},
        Bit{c1, 19, "sse4.1"}, Bit{c1, 20, "sse4.2"}, Bit{c1, 22, "movbe"}, Bit{c1, 23, "popcnt"},
        Bit{c1, 27, "osxsave"}, Bit{c1, 28, "avx"}, Bit{c1, 29, "f16c"}})
    if (!(f.reg >> f.bit & 1u)) return f.name;
  // The operating system must save the AVX registers (XCR0 bits 1 and 2).
  unsigned xcr0_low, xcr0_high;
  __asm__ volatile("xgetbv" : "=a"(xcr0_low), "=d"(xcr0_high) : "c"(0));
  if ((xcr0_low & 0x6u) != 0x6u) return "avx state saved by the operating system";
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return "cpuid leaf 7";
  const unsigned b7 = b;
  for (const Bit& f : {Bit{b7, 3, "bmi"}, Bit{b7, 5, "avx2"}, Bit{b7, 8, "bmi2"}})
    if (!(f.reg >> f.bit & 1u)) return f.name;
  if (!__get_cpuid(0x80000001u, &a, &b, &c, &d)) return "cpuid leaf 0x80000001";
  const unsigned e1 = c;
  for (const Bit& f : {Bit{e1, 0, "lahf_lm"}, Bit{e1, 5, "lzcnt"}})
    if (!(f.reg >> f.bit & 1u)) return f.name;
  return nullptr;
}

}  // namespace

#ifdef STLIO_CPU_PROBE
int main() {
  const char* missing = missingV3Feature();
  if (missing) std::printf("%s", missing);
  return missing == nullptr ? 0 : 1;
}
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
