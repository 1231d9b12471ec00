#!/usr/bin/env bash
# The main job: install missing Debian packages, build (Release), and run the best scene teapour has.
# Until the renderer and the pour land, that is the WCSPH dam break, headless: PLY frames and stats.csv
# in out/dam_break/ (open the PLY files in ParaView or Blender). Extra arguments go to `teapour run`.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)"
exec build/teapour run scenes/dam_break.json --out out/dam_break "$@"
