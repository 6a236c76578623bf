# A few seconds: two paper scenarios x the paper's planner and classical IBVS. Used by tests/bench_test.cc.
# docs/bench.md describes the format.
name: smoke
description: "Two paper scenarios x potential_field and ibvs_classic"
scenarios:
  - file: ../scenarios/paper/known_planar.yaml
  - file: ../scenarios/paper/joint_limits.yaml
planners:
  - name: potential_field
  - name: ibvs_classic
