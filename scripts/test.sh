#!/usr/bin/env bash
# Quick start 2: install what is missing, build with tests, run the whole suite.
# BUILD_DIR / BUILD_TYPE and extra cmake arguments (e.g. -DFBA_SANITIZE=ON) are honoured.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The Khronos glTF validator (npm registry) for the export tests; three.js only
# matters where Debian's chromium is installed (the silhouette test skips otherwise).
npm ci --prefix tests/gltf_validator --no-audit --no-fund --loglevel=error
if command -v chromium >/dev/null 2>&1; then
  npm ci --prefix tests/threejs --no-audit --no-fund --loglevel=error
fi
bash scripts/build.sh -DFBA_BUILD_TESTS=ON "$@"
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
