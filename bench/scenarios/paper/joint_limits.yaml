# Joint-limit avoidance (the paper's section VII-E, Figs. 20-21), on the viper850 arm (docs/robots.md).
# The paper's own case is not given in numbers; this one was chosen by a seeded search so that:
#   straight_line                       -> joint 5 is driven into its limit (planned_min_joint_margin < 0)
#   potential_field with chi = 0        -> joint 5 still reaches its limit (visibility alone does not help)
#   potential_field (gamma = chi = 1)   -> success, every joint and every point kept inside
# The target is a 0.12 m square, 0.54 m in front of the initial camera; the desired camera is rotated by
# about 37 deg from the initial one (mostly about the optical axis).
name: joint_limits
description: "Joint limits (VII-E): straight and visibility-only paths hit joint 5; both potentials succeed"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 800, av: 800, auv: 0, u0: 320, v0: 240}
target:
  kind: planar4
  size_m: 0.12
desired:
  translation_m: [0.0638, -0.0426, 0.5870]
  theta_u_deg: [-7.472, 29.104, 104.026]
initial:
  frame: target_in_camera
  translation_m: [0.0440, 0.0095, 0.5426]
  theta_u_deg: [-12.193, 5.754, 67.028]
robot:
  model: viper850
  q_initial_rad: [-0.2276, -1.2021, 2.1253, 0.7718, 1.3073, 2.9646]
planner:
  name: potential_field
  options: {gamma: 1, chi: 1, alpha_px: 40, joint_influence: 0.1, n_poses: 500}
control:
  gain: 1.0
  period_s: 0.04
stop:
  convergence_px: 0.5
  extra_time_s: 20
