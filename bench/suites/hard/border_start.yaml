# Hard family border_start (docs/bench.md, "The hard families"): 500 generated cases x the planners that matter.
# The initial image is 10-40 px from the border: min_margin_px 5 for ompl_rrtconnect and nlopt_slsqp (their
# default 20 px margin would refuse most starts as invalid); potential_field keeps its own band (a start inside
# it only means a strong repulsion).
# Run: vsplan bench bench/suites/hard/border_start.yaml --out DIR --jobs 2
name: hard_border_start
description: "Hard family border_start, 500 cases"
seed: 1
scenarios:
  - {family: border_start, count: 500, seed: 1}
planners:
  - name: potential_field          # .g1 the paper's pseudo-inverse forces, .g2 gradient, .g3 gradient_visibility
    grid: {repulsion: [pseudo_inverse, gradient, gradient_visibility]}
  - name: potential_field          # the paper's form with the switch_repulsion escape (docs/potential_field.md)
    options: {repulsion: pseudo_inverse, escape: switch_repulsion}
  - name: ompl_rrtconnect
    options: {min_margin_px: 5}
  - name: nlopt_slsqp
    options: {min_margin_px: 5}
  - name: ibvs_classic
  - name: pbvs
