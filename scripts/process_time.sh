#!/usr/bin/env bash
# Whole-process time of one run against the start-up of the same binary and an empty process (issue 13):
#   bash scripts/process_time.sh [VSPLAN_BINARY] [REPEATS] [SCENARIO]
# Interleaves, REPEATS times (default 30), `vsplan run SCENARIO --out D`, `vsplan list planners` and /bin/true,
# so that the three see the same load, and prints for each the median wall time with its min and max, the
# ratios of the medians, the dynamic loader's relocation counts (LD_DEBUG=statistics) and the number of
# shared libraries (ldd). Also the load (uptime) before and after: on a loaded machine the wall times stretch.
set -euo pipefail
cd "$(dirname "$0")/.."
VS=$(realpath "${1:-build/vsplan}")
N=${2:-30}
SCENARIO=${3:-bench/scenarios/paper/known_planar.yaml}
T=$(mktemp -d /tmp/vsplan-ptime.XXXXXX)
trap 'rm -rf "$T"' EXIT
echo "load before: $(uptime)"
# One timed command: its wall time in ms (bash's EPOCHREALTIME, microseconds) appended to $T/NAME.
timed() {
  local name=$1; shift
  local a b
  a=$EPOCHREALTIME
  "$@" > /dev/null 2>&1
  b=$EPOCHREALTIME
  echo "$a $b" | awk '{printf "%.3f\n", ($2 - $1) * 1000}' >> "$T/$name"
}
"$VS" run "$SCENARIO" --out "$T/warm" > /dev/null 2>&1  # page cache warm
for i in $(seq 1 "$N"); do
  timed run "$VS" run "$SCENARIO" --out "$T/out$i"
  timed list "$VS" list planners
  timed true /bin/true
  rm -rf "$T/out$i"
done
echo "load after:  $(uptime)"
stats() { sort -g "$T/$1" | awk -v name="$1" '{v[NR] = $1} END {
  m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
  printf "%-5s median %8.2f ms  min %8.2f  max %8.2f  (n = %d)\n", name, m, v[1], v[NR], NR }'; }
stats run; stats list; stats true
med() { sort -g "$T/$1" | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
awk -v r="$(med run)" -v l="$(med list)" -v t="$(med true)" 'BEGIN {
  printf "ratios of medians: run / list = %.2f, run / true = %.1f, list / true = %.1f\n", r / l, r / t, l / t }'
echo "shared libraries (ldd): $(ldd "$VS" | grep -c '=>\|ld-linux')"
LD_DEBUG=statistics "$VS" list planners 2>&1 >/dev/null |
  awk '/number of relocations:/ && !r {r = $NF} /relocations from cache:/ && !c {c = $NF}
       /relative relocations:/ && !rr {rr = $NF} /final number of relocations:/ {f = $NF}
       END {printf "relocations at start-up (LD_DEBUG=statistics, list planners): %s symbol (%s from cache), %s relative; final %s\n", r, c, rr, f}'
LD_DEBUG=statistics "$VS" run "$SCENARIO" --out "$T/reloc" 2>&1 >/dev/null |
  awk '/final number of relocations:/ {f = $NF} END {printf "final relocations (run, after any dlopen): %s\n", f}'
