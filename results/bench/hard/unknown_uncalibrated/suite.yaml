# Hard family unknown_uncalibrated (issue 26, docs/bench.md "The hard families", docs/simulation.md "Robust under
# calibration errors"): 500 generated cases (unknown target, every intrinsic off by 10-50 % of either sign, dhat*
# off by up to a factor 2, 100-180 deg near the optical axis, 0.3-0.8 m moves, 0.5 px noise in about 30 %) x the
# planners that matter x the closed loop: `default` (replanning from the current image and the adaptive
# intrinsics, the defaults) and `today` (the paper's single plan and model matrix, the default before issue 26).
# Run: vsplan bench bench/suites/hard/unknown_uncalibrated.yaml --out DIR --jobs 2
name: hard_unknown_uncalibrated
description: "Hard family unknown_uncalibrated, 500 cases"
seed: 1
scenarios:
  - {family: unknown_uncalibrated, count: 500, seed: 1}
planners:
  - name: potential_field          # the default: repulsion gradient, joint_fade_radius 2, escape hybrid_rrtconnect
  - name: potential_field          # the paper's exact form (docs/potential_field.md)
    options: {preset: paper}
  - name: ompl_rrtconnect
  - name: nlopt_slsqp
  - name: ibvs_classic
variants:
  - name: default
  - name: today
    set: {control.replan: off, control.jacobian: model}
