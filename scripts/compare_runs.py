#!/usr/bin/env python3
"""Compares two runs.csv files cell by cell, timing columns aside (plan_time_ms, sim_time_ms, *_cpu_ms, over_budget, *wall*).

Usage: compare_runs.py A/runs.csv B/runs.csv. Exit 0 and one line when they are equal, 1 with the first
difference otherwise. Used by scripts/slurm_test.sh and scripts/parallel_test.sh.
"""
import csv
import sys


def timing(name):
    return name in ("plan_time_ms", "sim_time_ms", "over_budget") or name.endswith("_cpu_ms") or "wall" in name


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"compare_runs: {path}: empty")
    keep = [i for i, h in enumerate(rows[0]) if not timing(h)]
    return rows[0], [[r[i] for i in keep] for r in rows]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: compare_runs.py A/runs.csv B/runs.csv")
    ha, a = load(sys.argv[1])
    hb, b = load(sys.argv[2])
    if ha != hb:
        print(f"compare_runs: headers differ: {sys.argv[1]} vs {sys.argv[2]}")
        return 1
    if len(a) != len(b):
        print(f"compare_runs: {len(a) - 1} rows in {sys.argv[1]}, {len(b) - 1} in {sys.argv[2]}")
        return 1
    for k, (ra, rb) in enumerate(zip(a, b)):
        if ra != rb:
            col = next(i for i, (x, y) in enumerate(zip(ra, rb)) if x != y)
            print(f"compare_runs: row {k}: column {a[0][col]}: {ra[col]!r} != {rb[col]!r}")
            return 1
    print(f"compare_runs: equal: {len(a) - 1} rows x {len(a[0])} columns (timing columns aside)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
