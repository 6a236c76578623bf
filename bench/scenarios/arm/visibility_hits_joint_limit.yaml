# Visibility alone acts and still drives a joint into its limit (the paper's section VII-E, Figs. 20-21), on the
# afma6 arm: case 83 of the generated family arm_workspace, seed 3, as the family was before its joint_margin and
# same-side checks (docs/bench.md; `vsplan generate arm_workspace --seed 3 --index 83` wrote these numbers then). joint_limits.yaml does not show this: its image margin stays above the
# band, so its visibility-only path is the straight one. Here (alpha_px 40; tests/bench_test.cc,
# ArmScenarios.VisibilityAloneActsAndStillHitsAJointLimit):
#   straight_line                          -> a point leaves the image (planned margin -13.0 px) and joint 4
#                                             leaves its range (planned joint margin -0.217)
#   potential_field, chi = 0, paper's form -> the visibility force keeps every point inside (planned margin
#                                             24.2 px, the path bends away from the straight one) but joint 4
#                                             still leaves its range (planned joint margin -0.217)
#   potential_field, both potentials, the paper's exact form -> local_minimum (the joint barrier stalls it)
#   potential_field (the default: gradient, joint fade, escape hybrid_rrtconnect) -> success, every point and
#                                             every joint kept inside
name: visibility_hits_joint_limit
description: "Visibility alone bends the path and still hits joint 4's limit (VII-E, Figs. 20-21); the default succeeds"
camera:
  width_px: 640
  height_px: 480
  intrinsics: {au: 400, av: 400, auv: 0, u0: 320, v0: 240}
target:
  kind: planar4
  size_m: 0.12
desired:
  translation_m: [-0.086163269828485406, 0.089783923600894378, 0.51050895575169408]
  theta_u_deg: [-1.0307692077345094, 2.8715399324112232, -1.8268547409787108]
initial:
  frame: target_in_camera
  translation_m: [0.20354228535976399, 0.15967742171933974, 0.46094773458893656]
  theta_u_deg: [-4.448618970130358, -9.3700999162826673, -119.37391413796581]
robot:
  model: afma6
  q_initial_rad: [0.48895148416588619, -0.44025687798286356, 0.29979918772203878, -2.221968342843506, 0.59621445058952727, 0.23489779086255003]
planner:
  name: potential_field
  options: {alpha_px: 40}
control:
  gain: 1
  period_s: 0.04
  feed_forward: true
noise:
  sigma_px: 0
  seed: 1
stop:
  convergence_px: 0.5
  extra_time_s: 20
  max_time_s: 0
