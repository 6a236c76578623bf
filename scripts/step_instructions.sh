#!/usr/bin/env bash
# Callgrind instruction count of one potential-field step per repulsion mode, with and without the arm
# (docs/performance.md; the figures to beat are in bench/perf_baseline.txt).
# Usage: scripts/step_instructions.sh [PROBE]   (PROBE defaults to build/vsplan_perf_probe)
# Instructions per step = (Ir(2000 steps) - Ir(1000 steps)) / 1000: set-up and exit cancel out exactly.
set -euo pipefail
probe=${1:-build/vsplan_perf_probe}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ir() {  # total instructions of one probe run
  valgrind --tool=callgrind --callgrind-out-file="$tmp/out" "$probe" steps "$1" "$2" "$3" >/dev/null 2>"$tmp/err"
  sed -n 's/^summary: //p' "$tmp/out"
}
names=(pseudo_inverse gradient gradient_visibility)
for arm in 0 1; do
  for rep in 0 1 2; do
    a=$(ir "$rep" "$arm" 1000)
    b=$(ir "$rep" "$arm" 2000)
    echo "step repulsion=${names[$rep]} arm=$arm instructions_per_step $(( (b - a) / 1000 ))"
  done
done
