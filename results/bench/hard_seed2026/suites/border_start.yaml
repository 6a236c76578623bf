# Hard family border_start (docs/bench.md, "The hard families"): 500 generated cases x the planners that matter.
# The initial image is 10-40 px from the border: min_margin_px 5 for ompl_rrtconnect and nlopt_slsqp (their
# default 20 px margin would refuse most starts as invalid); potential_field keeps its own band (a start inside
# it only means a strong repulsion).
# Run: vsplan bench bench/suites/hard/border_start.yaml --out DIR --jobs 2
name: hard_border_start_seed2026
description: "Hard family border_start, 500 cases"
seed: 2026
scenarios:
  - {family: border_start, count: 200, seed: 2026}
planners:
  - name: potential_field          # the default: repulsion gradient, joint_fade_radius 2, escape hybrid_rrtconnect
  - name: potential_field          # the paper's exact form (docs/potential_field.md)
    options: {preset: paper}  # repulsion pseudo_inverse, escape raise_gains, joint_fade_radius 0
  - name: potential_field          # .g1 gradient, .g2 gradient_visibility, no fade, no escape
    grid: {repulsion: [gradient, gradient_visibility], escape: [raise_gains], joint_fade_radius: [0]}
  - name: potential_field          # the paper's form with the switch_repulsion escape
    options: {repulsion: pseudo_inverse, escape: switch_repulsion, joint_fade_radius: 0}
  - name: potential_field          # gradient with the joint fade: .g1 no escape, .g2 random_walk, .g3 virtual_goal
    grid: {repulsion: [gradient], joint_fade_radius: [2], escape: [raise_gains, random_walk, virtual_goal]}
  - name: ompl_rrtconnect
    options: {min_margin_px: 5}
  - name: nlopt_slsqp
    options: {min_margin_px: 5}
  - name: ibvs_classic
  - name: pbvs
