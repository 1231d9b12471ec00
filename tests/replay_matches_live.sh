#!/usr/bin/env bash
# The hand's pour, live and replayed, as a user would: teapour_view plays a scripted input log (the pot to
# 20 degrees, past the pouring angle of 30 to 52 at 0.6 s, back to 10 from 1.2 s, below 30 by 1.6 s) in
# its window under Xvfb. Stopped at 0.5 s no tea has left the spout; at 1.5 s it has and the cup holds
# some; from 1.8 to 2.2 s (the pot back below the pouring angle) no more leaves while the cup fills with
# what was in flight. The 1.5 s run records the MP4 and the input log; teapour_render --replay of that log,
# headless, ends with the same particle count and state hash. The recorded log holds the three tilts, the
# video one frame per simulated frame. Usage: replay_matches_live.sh TEAPOUR_VIEW TEAPOUR_RENDER SCENE
# SCRIPT WORKDIR
set -u
view=$1 render=$2 scene=$3 script=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
die() { echo "FAIL: $*"; exit 1; }
state_of() { grep -oE '[0-9]+ particles, final state hash [0-9a-f]+' "$1"; }
count_of() { grep -oE '[0-9]+ particles, final' "$1" | grep -oE '^[0-9]+'; }
cup_of() { grep -oE 'cup [0-9.]+ ml' "$1" | grep -oE '[0-9.]+'; }
at() { "$view" "$scene" --threads 2 --script "$script" --quit-at "$1" >"$work/at_$1.log" 2>&1 || die "the run to $1 s failed"; }

at 0.5
[ "$(count_of "$work/at_0.5.log")" = 0 ] || die "tea left the spout below the pouring angle: $(cat "$work/at_0.5.log")"
at 1.8
at 2.2
[ "$(count_of "$work/at_1.8.log")" = "$(count_of "$work/at_2.2.log")" ] ||
  die "tea left the spout after the pot was back below the pouring angle"
awk -v a="$(cup_of "$work/at_1.8.log")" -v b="$(cup_of "$work/at_2.2.log")" 'BEGIN { exit !(b >= a && a > 0) }' ||
  die "the cup should hold tea and keep it: $(cup_of "$work/at_1.8.log") ml at 1.8 s, $(cup_of "$work/at_2.2.log") ml at 2.2 s"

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
