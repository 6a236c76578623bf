# Issue 15, part 2: the timing law. The same planned path played three ways: the paper's uniform law at the
# file's period (paper), uniform at the period where its peaks meet the limits below (uniform), and the
# time-optimal TOPP-RA law under the same limits (topp); each with 0, 20 and 50 % intrinsic error (the poses
# estimated from the images, as in the paper). reference_duration_s is the time to traverse the path.
# docs/simulation.md ("Timing law") quotes the figures.  Run: vsplan bench bench/suites/timing.yaml --out results/bench/timing
name: timing
description: "Timing laws (paper uniform, uniform at the limits, topp) x intrinsic error 0/20/50 %"
seed: 1
scenarios:
  - file: ../scenarios/paper/known_planar.yaml
  - file: ../scenarios/paper/joint_limits.yaml
planners:
  - name: potential_field          # .g1 the paper's exact form (pseudo-inverse forces), .g2 gradient forces; both
                                   # without the default's escape and joint-band fade, so the timing laws play the
                                   # paper's paths (plans joint_limits under 50 % error with .g2); on joint_limits
                                   # (an arm) attraction auto makes both the joint descent (docs/potential_field.md)
    grid: {repulsion: [pseudo_inverse, gradient], escape: [raise_gains], joint_fade_radius: [0]}
variants:
  - name: paper
    set: {planner.poses: from_images}
    grid: &errors
      estimated_camera.error_percent: [0, 20, 50]
  - name: uniform
    set:
      planner.poses: from_images
      timing.law: uniform
      timing.max_image_speed_pxps: 100
      timing.max_linear_mps: 0.1
      timing.max_angular_radps: 0.5
      timing.max_linear_mps2: 0.2
      timing.max_angular_radps2: 1
      timing.max_joint_velocity: 0.5
      timing.max_joint_acceleration: 1
    grid: *errors
  - name: topp
    set:
      planner.poses: from_images
      timing.law: topp
      timing.max_image_speed_pxps: 100
      timing.max_linear_mps: 0.1
      timing.max_angular_radps: 0.5
      timing.max_linear_mps2: 0.2
      timing.max_angular_radps2: 1
      timing.max_joint_velocity: 0.5
      timing.max_joint_acceleration: 1
    grid: *errors
