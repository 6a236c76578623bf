# Hard family large_rotation (docs/bench.md, "The hard families"): 500 generated cases x the planners that matter.
# Run: vsplan bench bench/suites/hard/large_rotation.yaml --out DIR --jobs 2
name: hard_large_rotation_seed2026
description: "Hard family large_rotation, 500 cases"
seed: 2026
scenarios:
  - {family: large_rotation, count: 200, seed: 2026}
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
  - name: nlopt_slsqp
  - name: ibvs_classic
  - name: pbvs
