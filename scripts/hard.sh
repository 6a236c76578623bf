#!/usr/bin/env bash
# The hard benchmark families of issue 12 (docs/bench.md, "Hard families"): each bench/suites/hard/FAMILY.yaml
# (500 cases x 8 planner configurations) into results/bench/hard/FAMILY/. About 10 minutes with 2 jobs on a
# 2-core machine (arm_workspace alone about 5). Builds first, like the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
for f in bench/suites/hard/*.yaml; do
  family=$(basename "$f" .yaml)
  rm -rf "results/bench/hard/$family"
  build/vsplan bench "$f" --out "results/bench/hard/$family" --jobs 2
done
