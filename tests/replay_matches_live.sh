#!/usr/bin/env bash
# The hand's pour, live and replayed, as a user would: teapour_view plays a scripted input log (the pot to
# 20 degrees, past the pouring angle to 52, back to 10) in its window under Xvfb, records the MP4 and the
# input log, and stops at 1.5 s printing its state; teapour_render --replay of that log, headless, ends with
# the same particle count and state hash. The recorded log holds the three tilts, the video one frame per
# simulated frame. Usage: replay_matches_live.sh TEAPOUR_VIEW TEAPOUR_RENDER SCENE SCRIPT WORKDIR
set -u
view=$1 render=$2 scene=$3 script=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
die() { echo "FAIL: $*"; exit 1; }
state_of() { grep -oE '[0-9]+ particles, final state hash [0-9a-f]+' "$1"; }

"$view" "$scene" --threads 2 --script "$script" --quit-at 1.5 --record "$work/live.mp4" >"$work/live.log" 2>&1 ||
  die "the live run failed: $(cat "$work/live.log")"
live=$(state_of "$work/live.log")
[ -n "$live" ] || die "the live run printed no state: $(cat "$work/live.log")"
[ "$(grep -c ' tilt 2 ' "$work/live.inputs")" = 3 ] || die "the recorded log lacks the three tilts: $(cat "$work/live.inputs")"
grep -q '^1.5 end$' "$work/live.inputs" || die "the recorded log does not end at 1.5 s"
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$work/live.mp4")
[ "$frames" = 46 ] || die "the video has $frames frames, not the 46 of 1.5 s at 30 fps"

"$render" "$scene" --threads 2 --replay "$work/live.inputs" --quality realtime --width 160 --height 90 --no-mp4 \
  --out "$work/replay" >"$work/replay.log" 2>&1 || die "the replay failed: $(cat "$work/replay.log")"
replayed=$(state_of "$work/replay.log")
[ "$replayed" = "$live" ] || die "live: $live; replayed: $replayed"
echo "live and replayed: $live"
