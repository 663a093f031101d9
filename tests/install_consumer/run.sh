#!/usr/bin/env bash
# Installs the build into a temporary prefix, then builds and runs the consumer against it.
# Extra arguments go to the consumer's cmake (e.g. sanitizer link flags for a sanitized build).
set -euo pipefail
build_dir=$1
shift
src_dir=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$src_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" "$@" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
