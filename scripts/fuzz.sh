#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60),
# seeded from the sample files. Fails on any crash or sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/setup.sh
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFBA_FUZZ=ON \
  -DFBA_BUILD_TESTS=ON -DFBA_BUILD_BENCHMARKS=OFF >/dev/null
fuzzers=$(sed -n 's/^fba_add_fuzzer(\([a-z_0-9]*\).*/\1/p' tests/fuzz/CMakeLists.txt | sort)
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
  log=build-fuzz/$f.log
  if ! "./build-fuzz/tests/fuzz/$f" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix=build-fuzz/ "$corpus" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $f FAILED (log: $log, reproducer: build-fuzz/crash-* / timeout-* / oom-*)"
    exit 1
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "$log" || true
done
