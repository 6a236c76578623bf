# 1000 random displacements (the random_displacement family, docs/bench.md) x the paper's planner and
# classical IBVS.  Run: vsplan bench bench/suites/random.yaml --out results/bench/random
name: random
description: "1000 random displacements of a planar 4-point target x potential_field and ibvs_classic"
scenarios:
  - family: random_displacement
    count: 1000
    seed: 1
    size_m: 0.2
    translation_m: 0.2
    rotation_deg: 45
    margin_px: 20
planners:
  - name: potential_field
  - name: ibvs_classic
