# Hard family arm_workspace (docs/bench.md, "The hard families"): 500 generated cases x the planners that matter.
# Run: vsplan bench bench/suites/hard/arm_workspace.yaml --out DIR --jobs 2
name: hard_arm_workspace_seed2026
description: "Hard family arm_workspace, 500 cases"
seed: 2026
scenarios:
  - {family: arm_workspace, count: 200, seed: 2026}
planners:
  - name: potential_field          # the default: attraction auto (here the joint descent), escape hybrid_rrtconnect
  - name: potential_field          # the joint descent alone (docs/potential_field.md, "Joint-space attraction")
    options: {attraction: joint, escape: raise_gains}
  - name: potential_field          # the pose descent with the hybrid (the default before the joint descent)
    options: {attraction: pose}
  - name: potential_field          # the paper's exact form (docs/potential_field.md)
    options: {preset: paper}  # repulsion pseudo_inverse, escape raise_gains, joint_fade_radius 0, attraction pose
  - name: potential_field          # .g1 gradient, .g2 gradient_visibility, no fade, no escape (pose descent)
    grid: {attraction: [pose], repulsion: [gradient, gradient_visibility], escape: [raise_gains],
           joint_fade_radius: [0]}
  - name: potential_field          # the paper's form with the switch_repulsion escape
    options: {attraction: pose, repulsion: pseudo_inverse, escape: switch_repulsion, joint_fade_radius: 0}
  - name: potential_field          # gradient with the joint fade: .g1 no escape, .g2 random_walk, .g3 virtual_goal
    grid: {attraction: [pose], repulsion: [gradient], joint_fade_radius: [2],
           escape: [raise_gains, random_walk, virtual_goal]}
  - name: ompl_rrtconnect          # the budget of potential_field's hybrid search, deterministic (its default,
    options: {iterations: 1000000, time_s: 20}  # time_s 1 s of wall clock, depends on the machine's load)
  - name: nlopt_slsqp
  - name: ibvs_classic
  - name: pbvs
