# The robustness sweep of issue 6 as a suite: intrinsic error x pixel noise x latency, for the planned tracking
# law (potential_field) and classical IBVS, on the paper's known_planar and the random reference case. The
# planner's poses are estimated from the measured images (planner.poses: from_images, as in the paper). It
# replaces scripts/robustness_sweep.py: the grid is the suite's variant grid (docs/bench.md).
# docs/bench.md describes the format.  Run: vsplan bench bench/suites/robustness.yaml --out results/robustness
name: robustness
description: "Intrinsic error x pixel noise x latency (4 x 3 x 3), potential_field and ibvs_classic"
seed: 1
scenarios:
  - file: ../scenarios/paper/known_planar.yaml
  - file: ../scenarios/random/random_case.yaml
planners:
  - name: potential_field
  - name: ibvs_classic
variants:
  # With pixel noise the image never settles below sigma: the convergence threshold grows with it
  # (0.5 px + 2 sigma), so the noise level is one variant item each, with a grid of error x latency.
  - name: sigma0
    set: {planner.poses: from_images, noise.sigma_px: 0, stop.convergence_px: 0.5}
    grid: &grid
      estimated_camera.error_percent: [0, 20, 40, 50]
      disturbances.latency_periods: [0, 1, 2]
  - name: sigma0.5
    set: {planner.poses: from_images, noise.sigma_px: 0.5, stop.convergence_px: 1.5}
    grid: *grid
  - name: sigma1
    set: {planner.poses: from_images, noise.sigma_px: 1, stop.convergence_px: 2.5}
    grid: *grid
