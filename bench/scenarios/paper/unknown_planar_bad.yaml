# The paper's unknown planar target experiment (section VII-C, Figs. 13-15): the known_planar motion
# (t_i = -(300, 550, 120) mm in F*, theta-u = (28, 78, 147) deg; the convention of known_planar.yaml), with the
# planner given only the initial and desired images, the estimated intrinsics and an estimate dhat* of the
# plane distance. The target (a 0.105 m square) is placed so that d* = 0.35 m, as in the paper: its centre at
# (0.0872, 0.0557, 0.4799) m in F*, its plane turned by theta-u = (1.30, 53.04, -17.08) deg, chosen by a seeded
# search with every point at least 40 px inside both images.
#   bad calibration: 50% error on every intrinsic parameter, dhat* = 0.70 m
# Planner and speed (the same in the six unknown-target files): repulsion: gradient, because the paper's
# pseudo-inverse force ends in local_minimum on the coarse and bad calibrations (docs/potential_field.md);
# one planned pose every 0.16 s on the reference (25 Hz control): the tracking error is a lag that grows with
# the reference speed over the gain, and the paper states neither (docs/scenario.md, control.reference_period_s).
name: unknown_planar_bad
description: "Unknown planar target, bad calibration: 50% intrinsic error, dhat* = 0.70 m (VII-C)"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 800, av: 800, auv: 0, u0: 320, v0: 240}
estimated_camera:
  error_percent: 50
target:
  kind: planar4
  size_m: 0.105
  known: false
  d_hat_m: 0.7
desired:
  translation_m: [0.0872, 0.0557, 0.4799]
  theta_u_deg: [1.30, 53.04, -17.08]
initial:
  frame: camera_in_desired
  translation_mm: [-300, -550, -120]
  theta_u_deg: [28, 78, 147]
planner:
  name: potential_field
  options: {gamma: 1, chi: 1, alpha_px: 40, n_poses: 500, repulsion: gradient}
control:
  gain: 5.0
  period_s: 0.04
  reference_period_s: 0.16
stop:
  convergence_px: 0.5
  extra_time_s: 20
