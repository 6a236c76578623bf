#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds, then runs
#   - every shipped paper scenario with the planners it compares, one folder per run (trajectory.csv,
#     plan.csv, summary.json, camera.csv) under results/paper_runs/, and their table results/paper_runs/summary.md;
#   - the benchmark suites bench/suites/{paper,rotation,random}.yaml under results/bench/<suite>/
#     (runs.csv, summary.csv, table.md, table.tex, paired.csv, profiles.csv, anytime.csv, manifest.json,
#     ompl_GROUP.log);
#   - the robustness sweep of issue 6 (bench/suites/robustness.yaml, a variant grid) under results/robustness/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
VS=build/vsplan
OUT=results/paper_runs
rm -rf "$OUT"
mkdir -p "$OUT"
run() {  # run SCENARIO PLANNER LABEL [--set k=v ...]
  local sc=$1 planner=$2 label=$3
  shift 3
  "$VS" run "bench/scenarios/paper/$sc.yaml" --planner "$planner" "$@" --out "$OUT/$sc/$label"
}
# The OMPL and NLopt planners' hard image margin min_margin_px is set to the scenarios' potential-field band
# (alpha_px 40): two different guarantees, docs/planner_options.md.
# potential_field runs its default (docs/potential_field.md: gradient forces, joint-band fade, hybrid_rrtconnect
# escape); paper_form is the paper's exact method (pseudo-inverse forces, the paper's gain-raising escape, no fade).
PAPER_FORM=(--set planner.options.preset=paper)  # repulsion pseudo_inverse, escape raise_gains, joint_fade_radius 0
for p in potential_field straight_line ibvs_classic pbvs; do run known_planar "$p" "$p"; done
run known_planar potential_field paper_form "${PAPER_FORM[@]}"
run joint_limits potential_field paper_form "${PAPER_FORM[@]}"
for p in ompl_rrtconnect nlopt_slsqp; do run known_planar "$p" "$p" --set planner.options.min_margin_px=40; done
for p in potential_field straight_line; do run joint_limits "$p" "$p"; done
for p in ompl_rrtconnect nlopt_slsqp; do run joint_limits "$p" "$p" --set planner.options.min_margin_px=40; done
run joint_limits potential_field visibility_only "${PAPER_FORM[@]}" --set planner.options.chi=0  # Figs. 20-21
run joint_limits potential_field gradient_visibility --set planner.options.repulsion=gradient_visibility --set planner.options.attraction=pose  # the pose descent's form
run known_planar potential_field gradient_visibility --set planner.options.repulsion=gradient_visibility
run fig10 ibvs_classic ibvs_classic-error0 --set estimated_camera.error_percent=0
run fig10 ibvs_classic ibvs_classic-error40
run fig10 image_line image_line-error40
for v in correct coarse bad; do
  for t in planar nonplanar; do
    run "unknown_${t}_$v" potential_field potential_field
    run "unknown_${t}_$v" potential_field paper_form "${PAPER_FORM[@]}"
  done
done
python3 scripts/summarise.py "$OUT" > "$OUT/summary.md"
cat "$OUT/summary.md"
for suite in paper rotation random; do
  rm -rf "results/bench/$suite"
  "$VS" bench "bench/suites/$suite.yaml" --out "results/bench/$suite"
done
# Issue 15: the timing laws (under a second) in results/bench/timing/.
rm -rf results/bench/timing
"$VS" bench bench/suites/timing.yaml --out results/bench/timing
# The robustness sweep (intrinsic error x noise x latency) is a suite with a variant grid.
rm -rf results/robustness
"$VS" bench bench/suites/robustness.yaml --out results/robustness
bash scripts/figures.sh
