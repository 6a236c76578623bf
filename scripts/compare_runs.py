#!/usr/bin/env python3
"""Compares two runs.csv files cell by cell, timing columns aside (plan_time_ms, sim_time_ms, *_cpu_ms, over_budget, *wall*).

Usage: compare_runs.py [--max-diff] A/runs.csv B/runs.csv. Exit 0 and one line when they are equal, 1 with the
first difference otherwise. Used by scripts/slurm_test.sh and scripts/parallel_test.sh.
--max-diff: instead of stopping at the first difference, print for every column that differs the largest
absolute and relative difference of its numbers (and the row), or the number of rows whose text differs.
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


def max_diff(a, b):
    """Largest difference per column; returns the number of columns that differ."""
    differing = 0
    for col, name in enumerate(a[0]):
        worst_abs, worst_rel, worst_row, texts = 0.0, 0.0, 0, 0
        for k in range(1, len(a)):
            x, y = a[k][col], b[k][col]
            if x == y:
                continue
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                texts += 1
                continue
            d = abs(fx - fy)
            rel = d / max(abs(fx), abs(fy)) if d > 0 else 0.0
            if d != d or d > worst_abs:
                worst_abs, worst_row = d, k
            worst_rel = max(worst_rel, rel)
        if worst_abs > 0 or worst_abs != worst_abs or texts:
            differing += 1
            line = f"{name}: max |diff| {worst_abs:.3g} (row {worst_row}), max relative {worst_rel:.3g}"
            if texts:
                line += f", {texts} rows with different text"
            print(line)
    return differing


def main():
    args = sys.argv[1:]
    report = "--max-diff" in args
    args = [x for x in args if x != "--max-diff"]
    if len(args) != 2:
        sys.exit("usage: compare_runs.py [--max-diff] A/runs.csv B/runs.csv")
    sys.argv[1:] = args
    ha, a = load(sys.argv[1])
    hb, b = load(sys.argv[2])
    if ha != hb:
        print(f"compare_runs: headers differ: {sys.argv[1]} vs {sys.argv[2]}")
        return 1
    if len(a) != len(b):
        print(f"compare_runs: {len(a) - 1} rows in {sys.argv[1]}, {len(b) - 1} in {sys.argv[2]}")
        return 1
    if report:
        n = max_diff(a, b)
        print(f"compare_runs: {n} of {len(a[0])} columns differ over {len(a) - 1} rows (timing columns aside)")
        return 1 if n else 0
    for k, (ra, rb) in enumerate(zip(a, b)):
        if ra != rb:
            col = next(i for i, (x, y) in enumerate(zip(ra, rb)) if x != y)
            print(f"compare_runs: row {k}: column {a[0][col]}: {ra[col]!r} != {rb[col]!r}")
            return 1
    print(f"compare_runs: equal: {len(a) - 1} rows x {len(a[0])} columns (timing columns aside)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
