# Issue 15, part 3: the visual predictive tracker (control.tracker: predictive, planners/classic/predictive.h)
# against the paper's feed-forward tracking law on the same plans: the six unknown-target paper scenarios and
# known_planar, each with 20 % and 50 % intrinsic error, 0.5 px pixel noise and 2 periods of latency (the
# known target's poses estimated from the images, as in the paper; convergence at 1.5 px).
# docs/simulation.md ("Predictive tracker") quotes the figures.
# Run: vsplan bench bench/suites/predictive.yaml --out results/bench/predictive
name: predictive
description: "Feed-forward tracking law vs visual predictive tracker, 20/50 % intrinsic error, 0.5 px noise, latency 2"
seed: 1
scenarios:
  - file: ../scenarios/paper/known_planar.yaml
  - file: ../scenarios/paper/unknown_planar_correct.yaml
  - file: ../scenarios/paper/unknown_planar_coarse.yaml
  - file: ../scenarios/paper/unknown_planar_bad.yaml
  - file: ../scenarios/paper/unknown_nonplanar_correct.yaml
  - file: ../scenarios/paper/unknown_nonplanar_coarse.yaml
  - file: ../scenarios/paper/unknown_nonplanar_bad.yaml
planners:
  - name: potential_field
variants:
  - name: feed_forward
    set: &noisy {planner.poses: from_images, noise.sigma_px: 0.5, disturbances.latency_periods: 2, stop.convergence_px: 1.5}
    grid: &errors
      estimated_camera.error_percent: [20, 50]
  - name: predictive
    set: {planner.poses: from_images, noise.sigma_px: 0.5, disturbances.latency_periods: 2, stop.convergence_px: 1.5,
          control.tracker: predictive}
    grid: *errors
