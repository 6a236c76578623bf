#!/usr/bin/env python3
"""Robustness sweep (issue 6): intrinsic error x pixel noise x latency, for the planned tracking law
(potential_field) and classical IBVS, on the given scenarios. Writes OUT/sweep.csv and OUT/sweep.md.
The planner's poses are estimated from the measured images (planner.poses=from_images, as in the paper);
the convergence threshold is 0.5 px + 2 sigma.

usage: robustness_sweep.py VSPLAN OUT SCENARIO.yaml [SCENARIO.yaml ...]
"""
import csv
import itertools
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ERRORS = [0, 20, 40, 50]
NOISE = [0, 0.5, 1]
LATENCY = [0, 1, 2]
PLANNERS = ["potential_field", "ibvs_classic"]


def run(vsplan, scenario, planner, err, sigma, lat):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run")
        sets = [f"estimated_camera.error_percent={err}", f"noise.sigma_px={sigma}",
                f"disturbances.latency_periods={lat}", "planner.poses=from_images", "noise.seed=1",
                # With noise the image never settles below sigma: the convergence threshold grows with it.
                f"stop.convergence_px={0.5 + 2 * sigma}"]
        cmd = [vsplan, "run", scenario, "--planner", planner, "--out", out]
        for s in sets:
            cmd += ["--set", s]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode == 2 and "(invalid_input)" in p.stderr:
            return {"status": "invalid_input"}  # the planner refuses the problem: vsplan run exits 2, writes nothing
        if p.returncode != 0:
            return {"status": "error: " + p.stderr.strip()}
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)


def fmt(v):
    return "-" if v is None else (f"{v:.2f}" if isinstance(v, float) else str(v))


def main():
    vsplan, out_dir, scenarios = sys.argv[1], sys.argv[2], sys.argv[3:]
    os.makedirs(out_dir, exist_ok=True)
    grid = list(itertools.product(scenarios, PLANNERS, ERRORS, NOISE, LATENCY))
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as ex:
        results = list(ex.map(lambda g: run(vsplan, *g), grid))
    rows = []
    for (sc, pl, e, n, l), r in zip(grid, results):
        rows.append({"scenario": os.path.splitext(os.path.basename(sc))[0], "planner": pl, "error_percent": e,
                     "sigma_px": n, "latency_periods": l, "status": r.get("status"),
                     "max_tracking_error_px": r.get("max_tracking_error_px"),
                     "final_error_px": r.get("final_error_px"),
                     "tracked_min_margin_px": r.get("tracked_min_margin_px")})
    with open(os.path.join(out_dir, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out_dir, "sweep.md"), "w") as f:
        f.write("| scenario | planner | error % | sigma px | latency | status | max tracking px | final px | min margin px |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r[k]) for k in r) + " |\n")
    print(f"{len(rows)} runs -> {out_dir}/sweep.md")


if __name__ == "__main__":
    main()
