# The classical IBVS failure: rotation about the optical axis swept from 0 to 180 deg (19 cases, every 10 deg),
# for the planned tracking law and the classical controllers.  Run: vsplan bench bench/suites/rotation.yaml --out DIR
name: rotation
description: "Rotation about the optical axis, 0 to 180 deg, planned vs classical"
scenarios:
  - family: optical_axis_rotation
    count: 19
    seed: 1
    from_deg: 0
    to_deg: 180
planners:
  - name: potential_field
  - name: ibvs_classic
  - name: pbvs
  - name: ompl_rrtconnect
  - name: nlopt_slsqp
