#!/usr/bin/env bash
# Installs every Debian package fba needs (build, tests, video, glTF validation,
# the viewers the export is checked in: Blender, and Chromium for three.js;
# the `play` window: SDL2, and a virtual X server + xwd and xdotool to test it;
# the batch front ends: GNU parallel, Slurm + munge for its single-node test).
# Run as root on Debian 12 (uses sudo when not root). Installs only what is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libglm-dev libtinygltf-dev libstb-dev nlohmann-json3-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  ffmpeg pngcheck time
  blender chromium python3-numpy
  libsdl2-dev xvfb xauth x11-apps xdotool
  python3 parallel slurm-wlm munge
)
# Node.js + npm run the Khronos glTF validator in the tests; keep a Node.js
# that is already installed (e.g. from NodeSource, which bundles npm).
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
