#!/usr/bin/env bash
# The hard benchmark families of issue 12 (docs/bench.md, "Hard families"): each bench/suites/hard/FAMILY.yaml
# (500 cases x 12 planner configurations: potential_field's default, the paper's exact form, each repulsion,
# each escape and the hybrid, then ompl_rrtconnect (on arm_workspace with the hybrid's deterministic
# budget, iterations 1000000), nlopt_slsqp, ibvs_classic, pbvs) into OUT/FAMILY/, OUT the
# first argument (default results/bench/hard). About 25 minutes with 2 jobs on a loaded 2-core machine
# (arm_workspace alone about 10). Builds first, like the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results/bench/hard}"
bash scripts/build.sh
for f in bench/suites/hard/*.yaml; do
  family=$(basename "$f" .yaml)
  rm -rf "$out/$family"
  build/vsplan bench "$f" --out "$out/$family" --jobs 2
done
