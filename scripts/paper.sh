#!/usr/bin/env bash
# The main job of the README: every shipped paper scenario end to end with the planners it compares;
# outputs under results/paper/<scenario>/<planner>[-<variant>]/ and a summary table results/paper/summary.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
VS=build/vsplan
OUT=results/paper
mkdir -p "$OUT"
run() {  # run SCENARIO PLANNER LABEL [--set k=v ...]
  local sc=$1 planner=$2 label=$3
  shift 3
  "$VS" run "bench/scenarios/paper/$sc.yaml" --planner "$planner" "$@" --out "$OUT/$sc/$label"
}
for p in potential_field straight_line ibvs_classic pbvs; do run known_planar "$p" "$p"; done
for p in potential_field straight_line; do run joint_limits "$p" "$p"; done
run joint_limits potential_field visibility_only --set planner.options.chi=0
run fig10 ibvs_classic ibvs_classic-error0 --set estimated_camera.error_percent=0
run fig10 ibvs_classic ibvs_classic-error40
run fig10 image_line image_line-error40
python3 scripts/summarise.py "$OUT" > "$OUT/summary.md"
cat "$OUT/summary.md"
