#!/usr/bin/env bash
# The main job: install missing Debian packages, build (Release), and run the best thing teapour has.
# Until the solver lands this is the neighbour-search benchmark at N = 10k..1M on all cores.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)"
exec build/bench/sph_bench_neighbors --benchmark_filter='RebuildPlusPairPass' --benchmark_min_time=0.2 "$@"
