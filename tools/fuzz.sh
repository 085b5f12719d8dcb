#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan, and fuzzes each for a
# while. Usage: bash tools/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]
#   SECONDS_PER_TARGET  default 60; the documented long run is 600 (10 min per target)
#   TARGET              fuzz_pointcloud2 fuzz_livox fuzz_mcap fuzz_db3 fuzz_ros1_bag
#                       fuzz_run_config fuzz_daemon_config (default: all)
# The corpus grows in $STLIO_FUZZ_DIR (default out/fuzz/corpus/TARGET, seeded by fuzz_seeds and
# the shipped sensor configs) and is kept between runs; a crash leaves its input in
# out/fuzz/crashes/ and ends the script with status 1. Prints execs and coverage per target.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_pointcloud2 fuzz_livox fuzz_mcap fuzz_db3 fuzz_ros1_bag fuzz_run_config
    fuzz_daemon_config)
fi
build=${BUILD_DIR:-$here/build-fuzz}
work=${STLIO_FUZZ_DIR:-$here/out/fuzz}
bash "$here/tools/setup.sh"
export PATH="/usr/bin:$PATH"
export ASAN_OPTIONS="detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTLIO_BUILD_TESTS=OFF \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSTLIO_FUZZ=ON \
  -DSTLIO_SANITIZE=address,undefined > /dev/null
cmake --build "$build" -j "$(nproc)" --target fuzz_seeds "${targets[@]}"

mkdir -p "$work/crashes"
"$build/tests/fuzz/fuzz_seeds" "$work/seeds" > /dev/null
status=0
for t in "${targets[@]}"; do
  corpus="$work/corpus/$t"
  mkdir -p "$corpus"
  if [ -d "$work/seeds/$t" ]; then cp -n "$work/seeds/$t"/* "$corpus"/ 2> /dev/null || true; fi
  if [ "$t" = fuzz_run_config ]; then cp -n "$here"/config/sensors/*.yaml "$corpus"/; fi
  if [ "$t" = fuzz_daemon_config ]; then
    for f in "$here"/config/stliod.yaml "$here"/config/demo/stliod.yaml "$here"/config/drivers/*.yaml; do
      cp -n "$f" "$corpus/$(basename "$(dirname "$f")")-$(basename "$f")"
    done
  fi
  log="$work/$t.log"
  # Bag and cloud inputs are larger than libFuzzer's default 4 kB.
  if "$build/tests/fuzz/$t" "$corpus" -max_total_time="$seconds" -max_len=65536 -timeout=20 \
      -rss_limit_mb=4096 -artifact_prefix="$work/crashes/$t-" -print_final_stats=1 \
      > "$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log and $work/crashes/)"
    status=1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | grep -o '[0-9]*' || echo '?')
  echo "$t: $result, ${seconds} s, $execs execs, coverage $cov edges, corpus $(ls "$corpus" | wc -l) inputs"
done
exit $status
