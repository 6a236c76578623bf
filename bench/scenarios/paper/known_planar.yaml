# The paper's known planar target experiment (Mezouar & Chaumette 2002, section VII-B, Figs. 11-12).
#
# Displacement quoted by the paper: t = (300, 550, 120) mm, theta-u = (28, 78, 147) deg. The paper gives
# neither the frame convention nor where the target sits in the image, and the plain reading (the initial
# camera at t in F*, rotated by R(theta u)) puts the target behind the initial camera: the two optical axes
# are 58 deg apart and the camera centres sit on the wrong side for a 640x480, 800 px camera to see a common
# target. Our choice, written into `initial` below:
#   - theta-u is the rotation R_i of the initial camera relative to the desired one (X* = R_i X_i + t_i);
#   - the quoted translation is the motion the camera performs, from the initial to the desired position,
#     expressed in F*: t_i = -(300, 550, 120) mm.
#   - the target, a 0.11 m square, sits 0.47 m in front of the desired camera, slightly right of centre, its
#     plane tilted by theta-u = (-25, 28, -32) deg: chosen by a seeded search so that every point is at least
#     40 px inside both images (initial margin 42.9 px, desired margin 51.7 px).
# Without repulsion (straight_line) the points leave the image; with it (potential_field) they stay.
name: known_planar
description: "Known planar 4-point target, the paper's large displacement (VII-B)"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 800, av: 800, auv: 0, u0: 320, v0: 240}
target:
  kind: planar4
  size_m: 0.11
desired:
  translation_m: [0.08, 0.03, 0.47]
  theta_u_deg: [-25, 28, -32]
initial:
  frame: camera_in_desired
  translation_mm: [-300, -550, -120]
  theta_u_deg: [28, 78, 147]
planner:
  name: potential_field
  options: {gamma: 1, chi: 1, alpha_px: 40, n_poses: 500}
control:
  gain: 5.0   # lambda, 1/s: with lambda T = 0.2 the loop is well inside its discrete-time stability range
  period_s: 0.04
  feed_forward: true
noise:
  sigma_px: 0
  seed: 1
stop:
  convergence_px: 0.5
  extra_time_s: 20
