#!/usr/bin/env bash
# Quick start 2: install what is missing, build with tests, run the whole suite.
# BUILD_DIR / BUILD_TYPE and extra cmake arguments (e.g. -DFBA_SANITIZE=ON) are honoured.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The Khronos glTF validator and three.js (npm registry) for the export tests
# (three.js runs in Debian's chromium, which the setup installs).
npm ci --prefix tests/gltf_validator --no-audit --no-fund --loglevel=error
npm ci --prefix tests/threejs --no-audit --no-fund --loglevel=error
bash scripts/build.sh -DFBA_BUILD_TESTS=ON "$@"
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
