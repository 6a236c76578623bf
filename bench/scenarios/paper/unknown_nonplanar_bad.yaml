# The paper's unknown non-planar target (section VII-D, Figs. 16-19): 9 points on three planes, displacement
# t = (-672, -1062, 468) mm, theta-u = (30.6, 56, 137) deg. Here the plain reading keeps the target in view:
# (R_i, t_i) = (R(theta-u), t) is the initial camera in F* (X* = R_i X_i + t_i). (known_planar needs the
# opposite sign of t; the paper states neither.) The target
# (three_planes9, size 0.295 m, docs/scenario.md) sits 1.27 m in front of the desired camera, nearly frontal
# (theta-u = (-10.49, -2.46, 4.78) deg), chosen by a seeded search with every point about 40 px inside both
# images (measured: 39.3 px in the initial image, 57.2 px in the desired one, so alpha_px = 35 here: a start
# inside the band is an invalid start for the OMPL planners); Pi is the plane of points 1-3 (true d* = 1.21 m).
# The planner gets the two images only.
#   bad: 50% error on every intrinsic parameter, dhat* = 1.00 m
# Planner and speed (the same in the six unknown-target files): repulsion: gradient, because the paper's
# pseudo-inverse force ends in local_minimum on the coarse and bad calibrations (docs/potential_field.md);
# one planned pose every 0.16 s on the reference (25 Hz control): the tracking error is a lag that grows with
# the reference speed over the gain, and the paper states neither (docs/scenario.md, control.reference_period_s).
name: unknown_nonplanar_bad
description: "Unknown non-planar target, 50% intrinsic error, dhat* = 1.00 m (VII-D)"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 800, av: 800, auv: 0, u0: 320, v0: 240}
estimated_camera:
  error_percent: 50
target:
  kind: three_planes9
  size_m: 0.295
  known: false
  plane_points: [1, 2, 3]
  d_hat_m: 1.0
desired:
  translation_m: [0.2388, -0.1386, 1.2731]
  theta_u_deg: [-10.49, -2.46, 4.78]
initial:
  frame: camera_in_desired
  translation_mm: [-672, -1062, 468]
  theta_u_deg: [30.6, 56, 137]
planner:
  name: potential_field
  options: {gamma: 1, chi: 1, alpha_px: 35, n_poses: 800, repulsion: gradient}
control:
  gain: 5.0
  period_s: 0.04
  reference_period_s: 0.16
stop:
  convergence_px: 0.5
  extra_time_s: 20
