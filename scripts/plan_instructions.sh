#!/usr/bin/env bash
# Callgrind instruction count of one whole potential-field plan of known_planar (BM_PotentialFieldPlan500's
# work): (Ir(40 plans) - Ir(20 plans)) / 20, so that start-up cancels out. Usage: scripts/plan_instructions.sh [PROBE]
set -euo pipefail
probe=${1:-build/vsplan_perf_probe}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ir() {
  valgrind --tool=callgrind --callgrind-out-file="$tmp/out" "$probe" plans "$1" >/dev/null 2>"$tmp/err"
  sed -n 's/^summary: //p' "$tmp/out"
}
a=$(ir 20)
b=$(ir 40)
echo "plan known_planar instructions_per_plan $(( (b - a) / 20 ))"
