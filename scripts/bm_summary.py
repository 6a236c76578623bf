#!/usr/bin/env python3
"""Median, min and max of the CPU time of each Google Benchmark over its repetitions.

Usage: scripts/bm_summary.py BEFORE.json [AFTER.json]
The JSON files come from `vsplan_microbench --benchmark_repetitions=10 --benchmark_format=json
--benchmark_out=FILE` (per-repetition rows, i.e. without --benchmark_report_aggregates_only). With two files,
the medians are printed side by side with their ratio.
"""
import json
import statistics
import sys


def load(path):
    rows = {}
    units = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        rows.setdefault(b["run_name"], []).append(b["cpu_time"])
        units[b["run_name"]] = b["time_unit"]
    return rows, units


def fmt(xs, unit):
    return f"{statistics.median(xs):.4g} {unit} [{min(xs):.4g}, {max(xs):.4g}]"


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    a, ua = load(argv[1])
    b, _ = load(argv[2]) if len(argv) == 3 else ({}, {})
    for name, xs in a.items():
        line = f"{name:55s} {fmt(xs, ua[name]):32s}"
        if name in b:
            ys = b[name]
            line += f" -> {fmt(ys, ua[name]):32s} x{statistics.median(xs) / statistics.median(ys):.2f}"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
