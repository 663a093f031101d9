#!/usr/bin/env bash
# Batch throughput over the real corpus of ../shared (8 streams + 8 .fap): per clip
# `render --size 256x256 -o FRAMES --threads 1` and `export -o X.glb`, as
#   1. a plain shell loop (one clip after another, one core),
#   2. scripts/batch/fba-parallel -j 1 (the front end's overhead over the loop),
#   3. scripts/batch/fba-parallel -j JOBS (default: all cores).
# Prints wall and CPU seconds and clips per minute (per core for 3).
# usage: tests/bench/bench_batch.sh BUILD_DIR [SHARED_DIR] [JOBS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:?usage: bench_batch.sh BUILD_DIR [SHARED_DIR] [JOBS]}" && pwd)"
shared="$(cd "${2:-$here/../../../shared}" && pwd)"
jobs="${3:-$(nproc)}"
fbaplayer="$build/player/fbaplayer"
work="$build/bench_batch"
rm -rf "$work"
mkdir -p "$work"
{ find "$shared/conformance/fba/streams" -type f; find "$shared/data/fap" -type f -iname '*.fap'; } | sort > "$work/inputs.txt"
clips=$(wc -l < "$work/inputs.txt")
render='render {in} --size 256x256 -o {out}.frames --threads 1 --quiet --skip-existing'
export_='export {in} -o {out}.glb --skip-existing'

# Wall, user+sys seconds of a command (children included).
measure() {
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" > "$work/log" 2>&1 || true
  read -r wall user sys <<< "$(tail -1 "$work/time")"  # after "Command exited with non-zero status"
  echo "$wall $(echo "$user + $sys" | bc)"
}

loop() {
  mkdir -p "$work/loop"
  while read -r f; do
    n="$work/loop/$(basename "${f%.*}")"
    "$fbaplayer" render "$f" --size 256x256 -o "$n.frames" --threads 1 --quiet || true
    "$fbaplayer" export "$f" -o "$n.glb" > /dev/null || true
  done < "$work/inputs.txt"
}
export -f loop
export work fbaplayer

read -r loop_wall loop_cpu <<< "$(measure bash -c loop)"
read -r one_wall one_cpu <<< "$(measure "$here/../../scripts/batch/fba-parallel" -j 1 --fbaplayer "$fbaplayer" \
  "$work/inputs.txt" "$work/fe1" -c "$render" -c "$export_")"
read -r par_wall par_cpu <<< "$(measure "$here/../../scripts/batch/fba-parallel" -j "$jobs" --fbaplayer "$fbaplayer" \
  "$work/inputs.txt" "$work/feN" -c "$render" -c "$export_")"
tail -1 "$work/log"

rate() { echo "scale=1; $clips * 60 / $1" | bc; }
printf '%s clips, render 256x256 + export, load average %s\n' "$clips" "$(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-28s %8s %8s %12s\n' "" "wall s" "cpu s" "clips/min"
printf '%-28s %8s %8s %12s\n' "plain loop (1 core)" "$loop_wall" "$loop_cpu" "$(rate "$loop_wall")"
printf '%-28s %8s %8s %12s\n' "fba-parallel -j 1" "$one_wall" "$one_cpu" "$(rate "$one_wall")"
printf '%-28s %8s %8s %12s\n' "fba-parallel -j $jobs" "$par_wall" "$par_cpu" "$(rate "$par_wall")"
printf 'per core: %s clips/min (wall, -j %s); %s clips per CPU-minute (loop), %s (front end)\n' \
  "$(echo "scale=1; $clips * 60 / $par_wall / $jobs" | bc)" "$jobs" "$(rate "$loop_cpu")" "$(rate "$one_cpu")"
printf 'front-end overhead over the loop: %s s wall, %s s cpu for %s jobs\n' \
  "$(echo "$one_wall - $loop_wall" | bc)" "$(echo "$one_cpu - $loop_cpu" | bc)" "$((clips * 2))"
