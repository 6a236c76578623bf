# Hard family unknown_calibrated (docs/bench.md, "The hard families"): 500 generated cases x the planners that matter.
# Run: vsplan bench bench/suites/hard/unknown_calibrated.yaml --out DIR --jobs 2
name: hard_unknown_calibrated
description: "Hard family unknown_calibrated, 500 cases"
seed: 1
scenarios:
  - {family: unknown_calibrated, count: 500, seed: 1}
planners:
  - name: potential_field          # .g1 the paper's pseudo-inverse forces, .g2 gradient, .g3 gradient_visibility
    grid: {repulsion: [pseudo_inverse, gradient, gradient_visibility]}
  - name: potential_field          # the paper's form with the switch_repulsion escape (docs/potential_field.md)
    options: {repulsion: pseudo_inverse, escape: switch_repulsion}
  - name: ompl_rrtconnect
  - name: nlopt_slsqp
  - name: ibvs_classic
  - name: pbvs                     # refused (invalid_input): PBVS needs the target model
