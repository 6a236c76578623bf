#!/usr/bin/env bash
# Callgrind instruction count of one whole run of known_planar (BM_RunKnownPlanar's work: plan, reference spline,
# closed loop, metrics): (Ir(20 runs) - Ir(10 runs)) / 10, so that start-up cancels out.
# Usage: scripts/run_instructions.sh [PROBE]
set -euo pipefail
probe=${1:-build/vsplan_perf_probe}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ir() {
  valgrind --tool=callgrind --callgrind-out-file="$tmp/out" "$probe" runs "$1" >/dev/null 2>"$tmp/err"
  sed -n 's/^summary: //p' "$tmp/out"
}
a=$(ir 10)
b=$(ir 20)
echo "run known_planar instructions_per_run $(( (b - a) / 10 ))"
