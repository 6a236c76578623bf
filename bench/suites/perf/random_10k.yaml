# The random suite (bench/suites/random.yaml) at 10k cases (5000 random displacements x potential_field and
# ibvs_classic): the suite-runner timing of issue 13 (scripts/suite_time.sh), not a results suite.
name: random_10k
description: "5000 random displacements of a planar 4-point target x potential_field and ibvs_classic"
scenarios:
  - family: random_displacement
    count: 5000
    seed: 1
    size_m: 0.2
    translation_m: 0.2
    rotation_deg: 45
    margin_px: 20
planners:
  - name: potential_field
  - name: ibvs_classic
