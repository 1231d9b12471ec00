#!/usr/bin/env bash
# The main demo: install missing Debian packages, build (Release), and show the best scene teapour has.
# The main demo is the pour (scenes/pour.json: a tilting teapot pours into a teacup, DFSPH): in a window
# (teapour_view, the realistic tea look at the realtime preset) where a display exists, otherwise rendered
# headless at the offline preset to out/pour_frames/frame_NNNNN.png plus pour.mp4 (with ffmpeg).
# Extra arguments go to the program that runs.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)"
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  echo "main: display found, opening the viewer (teapour_view)"
  exec build/teapour_view scenes/pour.json "$@"
fi
echo "main: no display, rendering headless frames (teapour_render)"
exec build/teapour_render scenes/pour.json --out out/pour_frames "$@"
