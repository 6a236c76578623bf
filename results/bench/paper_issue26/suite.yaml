# Every shipped paper scenario (bench/scenarios/paper/*.yaml) x every registered planner that makes sense on
# them, nominal and with a 20% intrinsic error plus 0.5 px of pixel noise (the known-target poses then estimated
# from the images, as in the paper; convergence at 1.5 px). The anytime OMPL planners
# (ompl_rrtstar, ompl_prmstar, ompl_bitstar) are left out: they use all of their time budget on every case.
# docs/bench.md describes the format.  Run: vsplan bench bench/suites/paper.yaml --out results/bench/paper
name: paper_issue26
description: "Paper scenarios x planners, nominal and err20 (20% intrinsic error, 0.5 px noise)"
seed: 1
# A scenario item's `options` go to each planner of the suite that has the key: min_margin_px, the hard image
# margin of the OMPL and NLopt planners, is set to the scenario's potential-field band alpha_px (40 px, 35 px for
# the non-planar targets; fig10 keeps the default 20 px). The two are different guarantees (docs/planner_options.md):
# the band is where the repulsion acts, the margin a constraint on every planned point.
scenarios:
  - file: ../../bench/scenarios/paper/fig10.yaml
  - {file: ../../bench/scenarios/paper/joint_limits.yaml, options: {min_margin_px: 40}}
  - {file: ../../bench/scenarios/paper/known_planar.yaml, options: {min_margin_px: 40}}
  - {file: ../../bench/scenarios/paper/unknown_planar_correct.yaml, options: {min_margin_px: 40}}
  - {file: ../../bench/scenarios/paper/unknown_planar_coarse.yaml, options: {min_margin_px: 40}}
  - {file: ../../bench/scenarios/paper/unknown_planar_bad.yaml, options: {min_margin_px: 40}}
  - {file: ../../bench/scenarios/paper/unknown_nonplanar_correct.yaml, options: {min_margin_px: 35}}
  - {file: ../../bench/scenarios/paper/unknown_nonplanar_coarse.yaml, options: {min_margin_px: 35}}
  - {file: ../../bench/scenarios/paper/unknown_nonplanar_bad.yaml, options: {min_margin_px: 35}}
planners:
  - name: potential_field          # the default configuration (attraction auto, gradient, joint_fade_radius 2, escape
                                   # hybrid_rrtconnect)
  - name: potential_field          # the paper's exact form (pseudo-inverse forces, no fade, raise_gains)
    options: {preset: paper}
  - name: potential_field          # .g1 gradient, .g2 gradient_visibility (no fade, no escape; on joint_limits, an
                                   # arm, both are the joint descent of attraction auto: docs/potential_field.md)
    grid: {repulsion: [gradient, gradient_visibility], escape: [raise_gains], joint_fade_radius: [0]}
  - name: straight_line
  - name: ibvs_classic
  - name: pbvs
  - name: image_line
  - name: ompl_rrtconnect
  - name: nlopt_slsqp
  - name: nlopt_cobyla
variants:
  - name: nominal
  - name: err20
    set: {estimated_camera.error_percent: 20, noise.sigma_px: 0.5, stop.convergence_px: 1.5, planner.poses: from_images}
  - name: nominal_today
    set: {control.replan: off, control.jacobian: model}
  - name: err20_today
    set: {estimated_camera.error_percent: 20, noise.sigma_px: 0.5, stop.convergence_px: 1.5, planner.poses: from_images, control.replan: off, control.jacobian: model}

