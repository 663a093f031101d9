#!/bin/sh
# Regenerates samples/faces/*.glb from the shared source faces (../shared/data/faces),
# with their licence files and a NOTICE of how each was made.
#   usage: scripts/make_sample_faces.sh [BUILD_DIR] [SHARED_DIR]
# Needs a built fbaplayer (cmake --build BUILD_DIR --target fbaplayer).
# SHARED_DIR (default ../shared) may be anywhere: the listings name it ../shared,
# so the outputs are the same byte for byte wherever the shared data lives.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build}" && pwd)
cd "$here"  # relative paths below, so the listings (*.txt) carry no machine paths
shared=${2:-../shared}
player=$build/player/fbaplayer
src=$shared/data/faces
out=samples/faces
[ -x "$player" ] || { echo "error: $player not found (build the fbaplayer target)" >&2; exit 1; }
[ -d "$src" ] || { echo "error: $src not found" >&2; exit 1; }
mkdir -p "$out"

# The listing on stdin, with SHARED_DIR written as ../shared, to $1.
listing() {
  sed "s#$shared/#../shared/#g" > "$1"
}

# song: VRML head + Xface FDP (about 45 points); its TGAs are stored top-down.
"$player" face "$src/song/song.WRL" --fdp "$src/song/song.fdp" --flip-textures --place \
  --write "$out/song.glb" --fp-image "$out/song-fp.png" > "$out/song.txt.tmp"
listing "$out/song.txt" < "$out/song.txt.tmp"
install -m 644 "$src/song/LICENSE" "$out/song.LICENSE"

# mediapipe: canonical face (cm, MPEG-4 frame); eyes and mouth opened with cut_openings.
"$player" face "$src/mediapipe-canonical/canonical_face_model.obj" --fdp "scripts/faces/mediapipe.fdp.json" \
  --place --write "$out/mediapipe.glb" --fp-image "$out/mediapipe-fp.png" \
  --reference "$src/mediapipe-canonical/fp_reference.json" > "$out/mediapipe.txt.tmp"
listing "$out/mediapipe.txt" < "$out/mediapipe.txt.tmp"
install -m 644 "$src/mediapipe-canonical/LICENSE" "$out/mediapipe.LICENSE"

# cgal-head: OFF head looking along -X, closed mouth, eye holes.
"$player" face "$src/cgal-head/head.off" --fdp "scripts/faces/cgal-head.fdp.json" --place \
  --write "$out/cgal-head.glb" --fp-image "$out/cgal-head-fp.png" > "$out/cgal-head.txt.tmp"
listing "$out/cgal-head.txt" < "$out/cgal-head.txt.tmp"
rm -f "$out"/*.txt.tmp
install -m 644 "$src/cgal-head/COPYRIGHT-excerpt.txt" "$out/cgal-head.COPYRIGHT-excerpt.txt"

cat > "$out/NOTICE" <<'NOTE'
Sample faces for fba (MPEG-4 face animation), made by scripts/make_sample_faces.sh
with `fbaplayer face IN [--fdp F] --place --write OUT.glb`. Each .glb carries its
meshes, roles and MPEG-4 feature points in glTF extras (see README); *-fp.png show
the feature points (green: from the source FDP, yellow: placed by geometry,
cyan: explicit points without a vertex); *.txt is the command's listing (FPs, how
each was placed, FAPU).

song.glb       from shared/data/faces/song (Xface "song" head: VRML, TGA textures
               converted to embedded PNG, Xface FDP song.fdp), Apache License 2.0,
               see song.LICENSE. Feature points from song.fdp, the rest placed.
mediapipe.glb  from shared/data/faces/mediapipe-canonical (MediaPipe canonical face
               model, vertex = landmark id), Apache License 2.0, see
               mediapipe.LICENSE. Eyes and mouth opened (46 spanning triangles
               removed); all feature points placed by geometry.
cgal-head.glb  from shared/data/faces/cgal-head/head.off (CGAL sample data; the
               issue lists it as CC0; the upstream copyright note is in
               cgal-head.COPYRIGHT-excerpt.txt). Rotated from +Y up / -X front
               into the MPEG-4 frame, winding fixed; all feature points placed.
NOTE
echo "wrote $out"
