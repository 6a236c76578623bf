# The paper's Fig. 10 (section VII-A): a favourable configuration in which every point can move along a
# straight image line, for the comparison of a constant reference and a planned one under a 40% intrinsic
# error. Our choice of the configuration (the paper gives none): the initial camera is 0.1 m sideways,
# 0.08 m down and 0.25 m back from the desired pose and turned by 30 deg about its optical axis, in front of a
# 0.2 m square 0.6 m away. Classical IBVS with correct intrinsics moves every point within 1 px of its straight
# image segment here, so straight image lines are (nearly) realisable: a favourable case in the paper's sense.
#   ibvs_classic, error_percent 0  -> straight image lines (Fig. 10a)
#   ibvs_classic, error_percent 40 -> the lines bend (Fig. 10b)
#   image_line,   error_percent 40 -> the straight reference s*(t) is followed (Fig. 10c)
# The estimated camera scales every intrinsic parameter by 1.4 (estimated_camera.error_percent).
name: fig10
description: "Favourable small motion (pure translation) for the 40% intrinsic-error comparison of Fig. 10"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 800, av: 800, auv: 0, u0: 320, v0: 240}
estimated_camera:
  error_percent: 40
target:
  kind: planar4
  size_m: 0.2
desired:
  translation_m: [0, 0, 0.6]
  theta_u_deg: [0, 0, 0]
initial:
  frame: camera_in_desired
  translation_m: [0.1, 0.08, -0.25]
  theta_u_deg: [0, 0, 30]
planner:
  name: image_line
  options: {n_poses: 500}
control:
  gain: 3.0
  period_s: 0.04
stop:
  convergence_px: 0.5
  extra_time_s: 20
  max_time_s: 30
