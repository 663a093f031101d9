#!/usr/bin/env bash
# Quick start 1: install what is missing, build, and play a bundled FAP stream
# on the bundled Song face: PNG frames in out/joy/, a contact sheet
# out/joy_sheet.png and, when ffmpeg is installed, a video out/joy.mp4.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh -DFBA_BUILD_TESTS=OFF
mkdir -p out
video=()
command -v ffmpeg >/dev/null 2>&1 && video=(--video out/joy.mp4)
./build/player/fbaplayer render samples/streams/joy.fap -o out/joy --sheet out/joy_sheet.png "${video[@]}"
echo "demo: frames in out/joy/, contact sheet out/joy_sheet.png${video:+, video out/joy.mp4}"
