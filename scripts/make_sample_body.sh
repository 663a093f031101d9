#!/bin/sh
# Regenerates samples/bodies/makehuman.glb from the shared MakeHuman base body
# (../shared/data/bodies/makehuman), with its licence and a NOTICE of how it was made.
#   usage: scripts/make_sample_body.sh [BUILD_DIR] [SHARED_DIR]
# Needs a built fbaplayer (cmake --build BUILD_DIR --target fbaplayer).
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build}" && pwd)
cd "$here"
shared=${2:-../shared}
player=$build/player/fbaplayer
src=$shared/data/bodies/makehuman
out=samples/bodies
[ -x "$player" ] || { echo "error: $player not found (build the fbaplayer target)" >&2; exit 1; }
[ -d "$src" ] || { echo "error: $src not found" >&2; exit 1; }
mkdir -p "$out"

# Import (re-posed from MakeHuman's A-pose to the H-Anim neutral posture), place the head's
# feature points by geometry (fba/body/body_head.h: eyes opened, mouth cut), write the .glb,
# keep the listing (skeleton, joints the body lacks, re-pose notes).
"$player" body "$src" --place --write "$out/makehuman.glb" > "$out/makehuman.txt"
# The head as a face with its feature points drawn (placement check).
"$player" body "$out/makehuman.glb" --head "$out/makehuman-head.glb" > /dev/null
"$player" face "$out/makehuman-head.glb" --fp-image "$out/makehuman-fp.png" --size 900 > /dev/null
rm -f "$out/makehuman-head.glb"
install -m 644 "$src/LICENSE.ASSETS.md" "$out/makehuman.LICENSE.md"

cat > "$out/NOTICE" <<'NOTE'
Sample body for fba (MPEG-4 body animation), made by scripts/make_sample_body.sh with
`fbaplayer body ../shared/data/bodies/makehuman --write samples/bodies/makehuman.glb`.

makehuman.glb  from shared/data/bodies/makehuman (MakeHuman 1.x base mesh hm08, default
               skeleton and weights, commit a8bc2d54ff0ac92e78ff71431b1023eda42bf482),
               CC0 1.0, see makehuman.LICENSE.md. Skin (`body` group), eyeballs,
               teeth and tongue from the helper geometry; metres, soles on y = 0.
               The 163 MakeHuman bones become 69 H-Anim joints (glTF node names,
               the table is in player/io/body_makehuman.cpp and in the scene's
               extras.mpeg4.body.bone_map); weights summed per joint, 4 per vertex.
               Re-posed from MakeHuman's A-pose to the H-Anim neutral posture (arms
               down, palms facing the thighs; arms 8 degrees out so the hands clear
               the thighs), which is the bind pose: all-zero BAPs show it.
               The head's MPEG-4 feature points are placed by geometry
               (fba/body/body_head.h: the eye sockets hidden behind the eyeballs
               opened, the stomion on the outer lip profile, the rest by
               fba/face/fp_placement, the lips cut apart along the mouth line) and
               stored in the meshes' and scene's extras.mpeg4.feature_points.
makehuman.txt  the command's listing (joints, centres, joints the body lacks, the
               FPs with the rule that placed each).
makehuman-fp.png  the head (fbaplayer body --head) with its feature points drawn.
NOTE
echo "wrote $out"
