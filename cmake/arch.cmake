# STLIO_ARCH: the instruction set the project is compiled for.
#   auto      x86-64-v3 (AVX2, FMA, BMI2) on an x86-64 machine that has it, else the baseline;
#             the baseline too when cross-compiling (the building machine says nothing then)
#   portable  the compiler's baseline (x86-64, armv8-a): runs on any CPU of the architecture
#   other     passed to -march as is (native, x86-64-v2, znver4, ...), unchecked at start
# The 4-D moments and normals are 4-vectors of doubles, one AVX register each: x86-64-v3 makes
# the pipeline about 8-11 % faster per scan (tools/bench/README.md). An x86-64-v3 build carries
# cmake/cpu_check.cpp in every executable, which stops it on an older CPU with a clear message.
set(STLIO_ARCH "auto" CACHE STRING "Instruction set: auto, portable, or a -march value")

set(_stlio_march "")
if(STLIO_ARCH STREQUAL "auto")
  if(CMAKE_CROSSCOMPILING)
    message(STATUS "stlio: cross-compiling, STLIO_ARCH=auto gives the baseline ISA")
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    try_run(_stlio_probe_run _stlio_probe_compiled ${CMAKE_BINARY_DIR}/cpu_probe
            SOURCES ${CMAKE_CURRENT_LIST_DIR}/cpu_check.cpp
            COMPILE_DEFINITIONS -DSTLIO_CPU_PROBE
            RUN_OUTPUT_VARIABLE _stlio_probe_missing)
    if(_stlio_probe_compiled AND _stlio_probe_run EQUAL 0)
      set(_stlio_march "x86-64-v3")
    else()
      message(STATUS "stlio: this machine lacks x86-64-v3 (${_stlio_probe_missing}): baseline ISA")
    endif()
  endif()
elseif(NOT STLIO_ARCH STREQUAL "portable")
  set(_stlio_march "${STLIO_ARCH}")
endif()

# Made before the directory's -march below, so it keeps the compiler's baseline (a -march in
# CMAKE_CXX_FLAGS is overridden for it too): the check must run on any x86-64 CPU.
add_library(stlio_cpu_check OBJECT ${CMAKE_CURRENT_LIST_DIR}/cpu_check.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  target_compile_options(stlio_cpu_check PRIVATE -march=x86-64)
endif()
if(_stlio_march)
  message(STATUS "stlio: compiling for -march=${_stlio_march} (STLIO_ARCH=${STLIO_ARCH})")
  add_compile_options(-march=${_stlio_march})
  if(_stlio_march STREQUAL "x86-64-v3")
    target_compile_definitions(stlio_cpu_check PRIVATE STLIO_REQUIRE_X86_64_V3)
  endif()
else()
  message(STATUS "stlio: compiling for the compiler's baseline ISA (STLIO_ARCH=${STLIO_ARCH})")
endif()
