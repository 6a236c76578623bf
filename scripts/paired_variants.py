#!/usr/bin/env python3
"""Paired comparison of the variants of a suite: for each scenario group and planner configuration, the success
counts of every variant against a reference variant on the same cases (both, only the variant, only the
reference, neither), with Wilson 95 % intervals of the rates.

Usage: scripts/paired_variants.py RUNS_CSV REFERENCE_VARIANT [OUT_CSV]
(bench's paired.csv pairs planner configurations within a variant; this pairs variants, e.g. a new default of
the closed loop against the old one, issue 26.)"""
import csv
import math
import sys
from collections import defaultdict


def wilson(k, n, z=1.96):
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    m = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return 100 * (m - h), 100 * (m + h)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1], newline="")))
    ref = sys.argv[2]
    if ref not in {r["variant"] for r in rows}:
        sys.exit(f"{sys.argv[1]}: no variant named {ref}")
    ok = defaultdict(dict)  # (group, planner, options, variant) -> {scenario: success}
    for r in rows:
        if r["status"] == "invalid_input":
            continue
        ok[(r["scenario_group"], r["planner"], r["options"], r["variant"])][r["scenario"]] = r["status"] == "success"
    out = [["scenario_group", "planner", "options", "variant", "reference", "n", "variant_success",
            "variant_ci95_lo", "variant_ci95_hi", "reference_success", "reference_ci95_lo", "reference_ci95_hi",
            "both", "only_variant", "only_reference", "neither"]]
    for (g, p, o, v), cases in ok.items():
        if v == ref:
            continue
        base = ok.get((g, p, o, ref))
        if base is None:
            continue
        common = sorted(set(cases) & set(base))
        a = sum(cases[c] for c in common)
        b = sum(base[c] for c in common)
        both = sum(cases[c] and base[c] for c in common)
        n = len(common)
        out.append([g, p, o, v, ref, n, a, *("%.1f" % x for x in wilson(a, n)), b, *("%.1f" % x for x in wilson(b, n)),
                    both, a - both, b - both, n - a - b + both])
    w = csv.writer(open(sys.argv[3], "w", newline="") if len(sys.argv) > 3 else sys.stdout)
    w.writerows(out)


if __name__ == "__main__":
    main()
