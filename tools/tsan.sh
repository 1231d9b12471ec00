#!/usr/bin/env bash
# ThreadSanitizer on the task pool (its held team and its plain loops), the counting sort, the grid rebuild
# and whole steps of both solvers (one and two threads, two worlds at once, a run restored mid-frame, the
# contacts), and the heat and steam effects (the air grid's slab-parallel loops, one thread against two). Debian's libtbb is not instrumented, so TSan cannot see oneTBB's hand-offs (it reported 118
# races inside oneTBB's own task objects); this build gives TaskPool its std::thread backend
# (SPH_TASKS=std): the same blocks, the same held team and claims, on threads TSan sees start and join.
# Built in build-tsan/ (RelWithDebInfo, g++); any report fails the run.
set -uo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPH_SANITIZE=thread -DSPH_TASKS=std \
  -DSPH_BUILD_RENDER=OFF -DSPH_BUILD_BENCH=OFF -DSPH_BUILD_TOOLS=OFF >/dev/null &&
  cmake --build build-tsan -j"$jobs" --target sph_tests || exit 1
filter='TaskPool.*:CountingSort.*:CellGrid.*:Collide.*:*HardCase.OneAndTwoThreadsGiveTheSameState*'
filter+=':*HardCase.TwoWorldsCoexistInOneProcess*:*WorldState.ARestoredRunEndsBitIdentical*'
filter+=':Heat.TwoBlocksInContactReachTheMassWeightedMean:Steam.TheAirIsTheSameOnOneThreadAndTwo'
filter+=':Steam.ARestoredRunContinuesExactly'
start=$(date +%s)
TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1" build-tsan/tests/sph_tests --gtest_filter="$filter" \
  | grep -vE '^\[ (RUN|      OK) '
status=${PIPESTATUS[0]}
echo "tsan: $(build-tsan/tests/sph_tests --gtest_filter="$filter" --gtest_list_tests | grep -c '^  ') tests in $(( $(date +%s) - start )) s, exit $status"
exit $status
