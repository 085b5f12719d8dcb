#!/usr/bin/env bash
# Builds stlio's tests with sanitizers (clang) in their own folders and runs them.
# Usage: bash tools/sanitize.sh thread             (TSan: the daemon's pipeline and DDS tests)
#        bash tools/sanitize.sh address,undefined  (ASan + UBSan: every test but the longest
#                                                   simulations; STLIO_SANITIZE_ALL=1: all)
# tools/test.sh (the README's test command, and CI) runs both after the Release tests.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
kind=${1:-thread}
build=${BUILD_DIR:-$here/build-sanitize-${kind//,/-}}
bash "$here/tools/setup.sh"
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"
export PATH="/usr/bin:$PATH"
# ccache hits across checkouts (CI builds a fresh clone each time).
export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=true
# Cyclone and TBB are not instrumented; their internal synchronisation is invisible to TSan, so
# the suppressions name them (config/tsan.supp). Project code is never suppressed.
export TSAN_OPTIONS="suppressions=$here/config/tsan.supp halt_on_error=1 second_deadlock_stack=1"
export ASAN_OPTIONS="detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1"
# clang: its TSan sees the lock-free queues' fences through readerwriterqueue's annotations
# (GCC 12 cannot, and refuses atomic_thread_fence under -fsanitize=thread).
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTLIO_BUILD_TESTS=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSTLIO_SANITIZE="$kind" > /dev/null
if [ "$kind" = thread ]; then
  cmake --build "$build" -j "$(nproc)" --target test_daemon_pipeline test_dds
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -R "test_daemon_pipeline|test_dds:"
else
  cmake --build "$build" -j "$(nproc)"
  # Under ASan + UBSan the simulation-heavy end-to-end cases take 1-4 min each (18 min for all
  # of them on 2 cores): by default they are left out, so that CI stays within its budget; the
  # code they run is under the sanitizers in the shorter cases. STLIO_SANITIZE_ALL=1 runs every
  # test (31 min here including the build).
  slow='test_daemon_e2e|test_lio:|a truck holding station|simulated points re-projected'
  slow+='|stlio-run on simulated VLP-16|given poses \(--poses\) are|the simulator is deterministic'
  if [ "${STLIO_SANITIZE_ALL:-0}" = 1 ]; then slow='^$'; fi
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -E "$slow"
fi
