#!/usr/bin/env bash
# Long-stream measurement (issue 9): a generated 1-minute and 1-hour stream
# (1 500 and 90 000 frames at 25 fps, every FAP moving), encoded to .fba, then
# decoded, animated and rendered to small frames; reports peak RSS of each run
# (/usr/bin/time -v). Memory must not depend on the stream's length.
#   bash scripts/long_stream.sh [BUILD_DIR] [SIZE]     (defaults: build 32x32)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
size=${2:-32x32}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for spec in 1min:1500 1hour:90000; do
  name=${spec%%:*}
  frames=${spec##*:}
  "$build/tests/bench/make_long_stream" "$work/$name.fap" "$frames" 25
  "$build/player/fbaplayer" encode "$work/$name.fap" -o "$work/$name.fba" >/dev/null
  mkdir -p "$work/$name"
  /usr/bin/time -v "$build/player/fbaplayer" render "$work/$name.fba" -o "$work/$name" --size "$size" --quiet \
    2>"$work/$name.time"
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/$name.time")
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/$name.time")
  count=$(find "$work/$name" -name 'frame_*.png' | wc -l)
  echo "$name: $frames frames, $(stat -c %s "$work/$name.fba") bytes .fba, rendered $count frames at $size in $wall, peak RSS $((rss / 1024)) MB"
  rm -rf "$work/$name"
done
