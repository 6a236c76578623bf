# Joint-limit avoidance (the paper's section VII-E, Figs. 20-21), on the viper850 arm (docs/robots.md).
# The paper's own case is not given in numbers; this one was chosen by a seeded search so that:
#   straight_line                       -> joint 5 is driven into its limit (planned_min_joint_margin < 0)
#   potential_field with chi = 0        -> joint 5 still reaches its limit (visibility alone does not help: the
#                                          image margin stays 130 px > alpha, so this path is the straight one)
#   potential_field (gamma = chi = 1)   -> success, every joint and every point kept inside
# The camera is a wide-angle one (a_u = a_v = 400 px, 77 x 62 deg field of view): with the 800 px camera of
# the other scenarios, every joint-limit detour the search found pushed the target out of the image, or took
# the elbow through its stretched-arm singularity (q3 = 1.79 rad), which the planner now refuses.
# The target is a 0.12 m square 0.46 m in front of the initial camera; the desired camera is turned by about
# 45 deg from the initial one.
name: joint_limits
description: "Joint limits (VII-E): straight and visibility-only paths hit joint 5; both potentials succeed"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 400, av: 400, auv: 0, u0: 320, v0: 240}
target:
  kind: planar4
  size_m: 0.12
desired:
  translation_m: [0.0740, -0.0747, 0.6394]
  theta_u_deg: [-31.453, -13.795, 90.505]
initial:
  frame: target_in_camera
  translation_m: [0.0037, -0.0183, 0.4609]
  theta_u_deg: [-10.005, -14.617, 50.637]
robot:
  model: viper850
  q_initial_rad: [0.4799, 0.1232, 3.4945, 0.9135, -1.4262, 3.5584]
planner:
  name: potential_field
  options: {gamma: 1, chi: 1, alpha_px: 40, joint_influence: 0.1, n_poses: 500}
control:
  gain: 1.0
  period_s: 0.04
stop:
  convergence_px: 0.5
  extra_time_s: 20
