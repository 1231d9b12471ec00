#!/usr/bin/env bash
# The main job: install missing Debian packages, build (Release), and show the best scene teapour has.
# Until the pour lands that is the WCSPH dam break: in a window (teapour_view) where a display exists,
# otherwise rendered headless to out/dam_break_frames/frame_NNNNN.png plus dam_break.mp4 (with ffmpeg).
# Extra arguments go to the program that runs.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)"
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  echo "main: display found, opening the viewer (teapour_view)"
  exec build/teapour_view scenes/dam_break.json "$@"
fi
echo "main: no display, rendering headless frames (teapour_render)"
exec build/teapour_render scenes/dam_break.json --out out/dam_break_frames "$@"
