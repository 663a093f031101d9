#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60),
# seeded from the sample files. Fails on any crash or sanitizer report. Prints the
# executions per harness at the end and flags those below MIN_EXECS (default
# 100000: too few to find anything; bound the input with tests/fuzz/<name>.max_len);
# with FUZZ_STRICT=1 a harness below MIN_EXECS fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
min_execs=${MIN_EXECS:-100000}
bash scripts/setup.sh
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFBA_FUZZ=ON \
  -DFBA_BUILD_TESTS=ON -DFBA_BUILD_BENCHMARKS=OFF >/dev/null
fuzzers=$(sed -n 's/^fba_add_fuzzer(\([a-z_0-9]*\).*/\1/p' tests/fuzz/CMakeLists.txt | sort)
cmake --build build-fuzz -j"$(nproc)" --target $fuzzers
summary=()
slow=0
for f in $fuzzers; do
  corpus=build-fuzz/corpus/$f
  mkdir -p "$corpus"
  # tests/fuzz/<fuzzer>.seeds lists glob patterns (relative to the checkout) of seed files.
  if [ -f "tests/fuzz/$f.seeds" ]; then
    while read -r pattern; do
      [ -n "$pattern" ] && for s in $pattern; do [ -f "$s" ] && cp -n "$s" "$corpus"/ || true; done
    done < "tests/fuzz/$f.seeds"
  fi
  # tests/fuzz/<fuzzer>.max_len bounds the input size (longer seeds are truncated).
  max_len=()
  [ -f "tests/fuzz/$f.max_len" ] && max_len=(-max_len="$(cat "tests/fuzz/$f.max_len")")
  echo "fuzz: $f for ${seconds}s ${max_len[*]:-}"
  log=build-fuzz/$f.log
  if ! "./build-fuzz/tests/fuzz/$f" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      "${max_len[@]}" -print_final_stats=1 -artifact_prefix=build-fuzz/ "$corpus" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $f FAILED (log: $log, reproducer: build-fuzz/crash-* / timeout-* / oom-*)"
    exit 1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n 1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  line=$(printf '%-20s %9s executions in %ss (%s/s), %s, peak %s MB' "$f" "${execs:-0}" "$seconds" \
    "$(( ${execs:-0} / seconds ))" "${cov:-cov: ?}" "${rss:-?}")
  echo "fuzz: $line"
  summary+=("$line")
  if [ "${execs:-0}" -lt "$min_execs" ]; then
    echo "fuzz: $f ran ${execs:-0} < $min_execs executions"
    summary[${#summary[@]}-1]+="  BELOW $min_execs"
    slow=1
  fi
done
echo "== fuzz executions per harness =="
printf '%s\n' "${summary[@]}"
if [ "$slow" -ne 0 ]; then
  if [ "${FUZZ_STRICT:-0}" = 1 ]; then
    echo "fuzz: FAILED: a harness ran fewer than $min_execs executions (see above)"
    exit 1
  fi
  echo "fuzz: warning: a harness ran fewer than $min_execs executions (FUZZ_STRICT=1 makes this an error)"
fi
