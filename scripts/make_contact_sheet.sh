#!/usr/bin/env bash
# Regenerates samples/contact_sheet.png: the 6 expressions (FAP 2) and 6
# visemes (FAP 1) of the default high-level table on the three sample faces
# (issue 6, like the paper's Fig. 8). Usage: scripts/make_contact_sheet.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
"$build/player/fbaplayer" sheet \
  "$here/samples/faces/song.glb" "$here/samples/faces/mediapipe.glb" "$here/samples/faces/cgal-head.glb" \
  --size 200 -o "$here/samples/contact_sheet.png"
