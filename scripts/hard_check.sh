#!/usr/bin/env bash
# The hard families on other cases than the committed ones: each bench/suites/hard/FAMILY.yaml with its case
# seed, its suite seed (the planners' seeds) and its case count replaced, run into OUT/FAMILY/. The committed
# results (results/bench/hard, scripts/hard.sh) are seed 1 and 500 cases; a rate that holds only there was tuned
# to them (docs/bench.md, "Other seeds").
# Usage: scripts/hard_check.sh SEED [COUNT] [OUT]   (COUNT default 200, OUT default out/hard_seedSEED)
# About 4 minutes for 200 cases with 2 jobs (arm_workspace alone about 3). Builds first, like the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 1 || ! "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/hard_check.sh SEED [COUNT] [OUT]  (SEED, COUNT: non-negative integers)" >&2
  exit 2
fi
seed="$1"
count="${2:-200}"
out="${3:-out/hard_seed$seed}"
if [[ ! "$count" =~ ^[1-9][0-9]*$ ]]; then
  echo "scripts/hard_check.sh: COUNT must be a positive integer, got '$count'" >&2
  exit 2
fi
bash scripts/build.sh
mkdir -p "$out/suites"
for f in bench/suites/hard/*.yaml; do
  family=$(basename "$f" .yaml)
  suite="$out/suites/$family.yaml"
  # The two seed lines and the count of the one scenario entry; refuse a suite file whose shape has changed
  # rather than run it half rewritten.
  sed -E -e "s/^seed: [0-9]+$/seed: $seed/" \
      -e "s/^(  - \{family: $family, count: )[0-9]+(, seed: )[0-9]+\}$/\1$count\2$seed}/" \
      -e "s/^name: (.*)$/name: \1_seed$seed/" "$f" > "$suite"
  if ! grep -q "^seed: $seed$" "$suite" || ! grep -q "family: $family, count: $count, seed: $seed}" "$suite"; then
    echo "scripts/hard_check.sh: $f does not have the expected seed and scenario lines; not run" >&2
    exit 2
  fi
  rm -rf "$out/$family"
  build/vsplan bench "$suite" --out "$out/$family" --jobs 2
done
echo "tables: python3 results/bench/hard/report.py FAMILY $out"
