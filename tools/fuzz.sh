#!/usr/bin/env bash
# libFuzzer on the scene loader, the STL loader (binary and ASCII), teapour's command line, the
# checkpoint reader with the world-state restore and the input log's parser, each for a fixed time (default 60 s; tools/fuzz.sh
# SECONDS), built with Clang 14 under AddressSanitizer +
# UndefinedBehaviorSanitizer in build-fuzz/. Each target starts from a copy of its committed starting inputs
# (tests/fuzz/corpus/<target>/), so the run does not change the tree. A crash, a hang (10 s) or a leak
# leaves its input as build-fuzz/crash_<target>-* and fails the run: turn it into a fixture in tests/data/
# with the message it must produce. Prints executions and coverage per target.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSPH_FUZZ=ON -DSPH_SANITIZE=address,undefined -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCH=OFF -DSPH_BUILD_RENDER=OFF \
  -DSPH_BUILD_TOOLS=OFF >/dev/null && cmake --build build-fuzz -j"$jobs" --target fuzz_scene fuzz_stl fuzz_cli fuzz_checkpoint fuzz_input_log || exit 1
status=0
for target in scene stl cli checkpoint input_log; do
  work=build-fuzz/corpus_$target
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus/$target/* "$work"/
  log=build-fuzz/fuzz_$target.log
  build-fuzz/tests/fuzz/fuzz_$target "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix=build-fuzz/crash_$target- >"$log" 2>&1
  rc=$?
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$')
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  echo "fuzz_$target: ${runs:-?} executions in ${seconds} s, ${cov:-no coverage line}, exit $rc"
  if [ $rc -ne 0 ]; then
    status=1
    grep -E 'ERROR|SUMMARY|artifact|Test unit written' "$log" | head -20
  fi
done
exit $status
