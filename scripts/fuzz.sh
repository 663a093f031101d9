#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60),
# seeded from the sample files. Fails on any crash or sanitizer report. Prints the
# executions per harness at the end (and its CPU time) and flags those below
# MIN_EXECS (default 100000: too few to find anything; bound the input with
# tests/fuzz/<name>.max_len).
# FUZZ_STRICT=1 (CI) makes that an error. A harness below MIN_EXECS that had
# less than 80% of a core (a busy machine, not a slow harness) is first run
# again on its corpus for the missing executions (at most 4 x SECONDS more);
# it fails if it still has fewer. The executions per second of CPU (what
# SECONDS of one core would give) are printed to show the margin.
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
# run_fuzzer NAME LOG ARGS...: runs a harness; its CPU seconds (user + sys) go to
# LOG.time. Exits on a crash, a timeout or a sanitizer report.
run_fuzzer() {
  local f=$1 log=$2
  shift 2
  if ! /usr/bin/time -f '%U %S' -o "$log.time.raw" "./build-fuzz/tests/fuzz/$f" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/ "$@" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $f FAILED (log: $log, reproducer: build-fuzz/crash-* / timeout-* / oom-*)"
    exit 1
  fi
  tail -n 1 "$log.time.raw" | awk '{ print $1 + $2 }' >"$log.time"
}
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
  run_fuzzer "$f" "$log" -max_total_time="$seconds" "${max_len[@]}" "$corpus"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  execs=${execs:-0}
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n 1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  # CPU seconds (user + sys) and what SECONDS of one core would give at that rate.
  cpu=$(tail -n 1 "$log.time")
  per_core=$(awk -v e="$execs" -v c="$cpu" -v s="$seconds" 'BEGIN { printf "%d", (c > 0 ? e * s / c : 0) }')
  line=$(printf '%-20s %9s executions in %ss (%s/s), %.0fs CPU (%s/s of CPU), %s, peak %s MB' "$f" "$execs" \
    "$seconds" "$(( execs / seconds ))" "$cpu" "$(( per_core / seconds ))" "${cov:-cov: ?}" "${rss:-?}")
  # The margin for a slower machine: a harness should manage twice MIN_EXECS per SECONDS of a core.
  [ "$per_core" -lt $(( 2 * min_execs )) ] && line+="  (margin < 2x: $per_core per ${seconds}s of CPU)"
  echo "fuzz: $line"
  summary+=("$line")
  if [ "$execs" -lt "$min_execs" ]; then
    # Did it have (most of) a core? Then it is too slow; else the machine was busy.
    busy=$(awk -v c="$cpu" -v s="$seconds" 'BEGIN { print (c < 0.8 * s ? 1 : 0) }')
    if [ "${FUZZ_STRICT:-0}" = 1 ] && [ "$busy" = 1 ]; then
      more=$(( min_execs - execs ))
      echo "fuzz: $f ran $execs < $min_execs executions with ${cpu}s of CPU in ${seconds}s (a busy machine): $more more"
      run_fuzzer "$f" "$log.more" -runs="$more" -max_total_time="$(( 4 * seconds ))" "${max_len[@]}" "$corpus"
      extra=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log.more" | tail -n 1)
      execs=$(( execs + ${extra:-0} ))
      summary[${#summary[@]}-1]+="  +${extra:-0} (busy machine: run again to $execs)"
    fi
    if [ "$execs" -lt "$min_execs" ]; then
      echo "fuzz: $f ran $execs < $min_execs executions"
      summary[${#summary[@]}-1]+="  BELOW $min_execs"
      slow=1
    fi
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
