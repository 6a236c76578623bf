#!/usr/bin/env bash
# Callgrind instruction count of the suite runner's whole process on the random suite at 1,000 cases
# (bench/suites/perf/random_1k.yaml, --jobs 1: plan + closed loop per case, the start-up, the suite's checks and
# the summary included), and that count per case. Exact where times are not (issue 13; the figure to beat is in
# bench/perf_baseline.txt). Usage: scripts/suite_instructions.sh [VSPLAN] [SUITE]
set -euo pipefail
cd "$(dirname "$0")/.."
vs=$(realpath "${1:-build/vsplan}")
suite=${2:-bench/suites/perf/random_1k.yaml}
command -v valgrind > /dev/null || { echo "suite_instructions: valgrind is needed (apt-get install valgrind)"; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$tmp/out" "$vs" bench "$suite" --out "$tmp/bench" --jobs 1 -q \
  > /dev/null 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
ir=$(sed -n 's/^summary: //p' "$tmp/out")
cases=$(($(wc -l < "$tmp/bench/runs.csv") - 1))
echo "suite $(basename "$suite" .yaml) jobs=1 instructions $ir cases $cases instructions_per_case $((ir / cases))"
