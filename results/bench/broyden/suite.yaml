# The tracking law under large calibration errors (docs/simulation.md, "Tracking under large calibration
# errors"): the hard family unknown_calibrated (500 cases, seed 1; 0-50 % intrinsic error, wrong d-hat*, poses
# reconstructed from the images) x the planners that matter x the interaction matrix of the tracker:
# `model` (the paper's law, the default) and `broyden` (the same law with Broyden's rank-one correction
# learned on line from the camera's own motion).
# Run: vsplan bench bench/suites/broyden.yaml --out DIR --jobs 2
name: broyden
description: "unknown_calibrated x tracker interaction matrix (model, broyden)"
seed: 1
scenarios:
  - {family: unknown_calibrated, count: 500, seed: 1}
planners:
  - name: potential_field          # the default configuration
  - name: ompl_rrtconnect
  - name: nlopt_slsqp
  - name: ibvs_classic
variants:
  - name: model
  - name: broyden
    set: {control.jacobian: broyden}
