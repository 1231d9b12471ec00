#!/usr/bin/env bash
# Renders scenes/pour_preview.png: the pour at t = 4.5 s, 800x450, offline preset, no text, quantised to
# 256 colours with ffmpeg's palette filters so the committed still stays well under 300 KB.
# Needs a Release build in build/ (tools/main.sh or tools/test.sh makes one) and ffmpeg.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/teapour_render
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" scenes/pour.json --duration 4.5 --fps 0.22222 --width 800 --height 450 --no-text --no-mp4 --out "$tmp"
ffmpeg -loglevel error -y -i "$tmp/frame_00001.png" \
  -vf "split[a][b];[a]palettegen=max_colors=256:stats_mode=full[p];[b][p]paletteuse=dither=sierra2_4a" \
  scenes/pour_preview.png
ls -l scenes/pour_preview.png
