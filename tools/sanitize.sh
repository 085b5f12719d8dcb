#!/usr/bin/env bash
# Builds the daemon's pipeline and DDS tests with a sanitizer in its own folder and runs them.
# Usage: bash tools/sanitize.sh thread            (TSan: the pipeline's threads and queues)
#        bash tools/sanitize.sh address,undefined (ASan + UBSan)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
kind=${1:-thread}
build=${BUILD_DIR:-$here/build-sanitize-${kind//,/-}}
bash "$here/tools/setup.sh"
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"
export PATH="/usr/bin:$PATH"
# Cyclone and TBB are not instrumented; their internal synchronisation is invisible to TSan, so
# the suppressions name them (config/tsan.supp). Project code is never suppressed.
export TSAN_OPTIONS="suppressions=$here/config/tsan.supp halt_on_error=1 second_deadlock_stack=1"
export ASAN_OPTIONS="detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1"
# clang: its TSan sees the lock-free queues' fences through readerwriterqueue's annotations
# (GCC 12 cannot, and refuses atomic_thread_fence under -fsanitize=thread).
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTLIO_BUILD_TESTS=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSTLIO_SANITIZE="$kind" > /dev/null
cmake --build "$build" -j "$(nproc)" --target test_daemon_pipeline test_dds
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -R "test_daemon_pipeline|test_dds:"
