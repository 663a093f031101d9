#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60),
# seeded from the sample files. Fails on any crash or sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/setup.sh
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFBA_FUZZ=ON \
  -DFBA_BUILD_TESTS=ON -DFBA_BUILD_BENCHMARKS=OFF >/dev/null
fuzzers=$(find tests/fuzz -name 'fuzz_*.cpp' -exec basename {} .cpp \; | sort)
cmake --build build-fuzz -j"$(nproc)" --target $fuzzers
for f in $fuzzers; do
  corpus=build-fuzz/corpus/$f
  mkdir -p "$corpus"
  # tests/fuzz/<fuzzer>.seeds lists glob patterns (relative to the checkout) of seed files.
  if [ -f "tests/fuzz/$f.seeds" ]; then
    while read -r pattern; do
      [ -n "$pattern" ] && for s in $pattern; do [ -f "$s" ] && cp -n "$s" "$corpus"/ || true; done
    done < "tests/fuzz/$f.seeds"
  fi
  echo "fuzz: $f for ${seconds}s"
  "./build-fuzz/tests/fuzz/$f" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$corpus" 2>&1 | tail -n 3
done
