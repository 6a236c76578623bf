# Issue 26: the new closed-loop default against today's on the other families, with and without noise.
name: issue26_families
description: "the closed-loop default (replan + adaptive) against the paper's single plan and model matrix, other families"
seed: 1
scenarios:
  - {family: unknown_calibrated, count: 500, seed: 1}
  - {family: given_displacement, count: 150, seed: 6}
  - {family: large_rotation, count: 150, seed: 6}
  - {family: border_start, count: 150, seed: 6}
  - {family: arm_workspace, count: 150, seed: 6}
planners:
  - name: potential_field
variants:
  - name: default
  - name: today
    set: {control.replan: off, control.jacobian: model}
  - name: default_noise
    set: {noise.sigma_px: 0.5, stop.convergence_px: 1.5}
  - name: today_noise
    set: {control.replan: off, control.jacobian: model, noise.sigma_px: 0.5, stop.convergence_px: 1.5}
