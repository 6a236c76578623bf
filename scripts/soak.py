#!/usr/bin/env python3
"""Random soak (issue 10; docs/testing.md, "Random soak"): not part of ctest.

N seeded random scenarios (4-12 points, planar and not, skewed intrinsics, initial rotations up to 180 deg,
with and without the two arms, known and unknown targets, calibration errors and pixel noise), each run by
`vsplan run` with every registered planner (one process per run, so that a crash or a hang is one run). Counts
per planner: crashes (killed by a signal, or an exit status other than 0, 1, 2), hangs (no exit within the
timeout), NaN/Inf anywhere in summary.json, trajectory.csv or plan.csv, and statuses whose meaning is violated
(`success` with a negative tracked margin, or a final error above stop.convergence_px + 5 noise.sigma_px (NoiseAllowancePx)).
Exit status 2 (input refused at load, one line) is counted as `refused`, with its reasons.

usage: soak.py [--vsplan build/vsplan] [--n 100] [--seed 1] [--jobs 2] [--timeout 120] [--out soak-out]
Every failing run keeps its scenario and command line in OUT/failures/. The same (seed, n) gives the same
scenarios on any machine: every draw comes from random.Random(f"{seed}/{index}").
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys

WIDTH, HEIGHT, MARGIN_PX = 640, 480, 10.0


def rot(axis, angle):
    """Rotation matrix (rows) of `angle` rad about the unit `axis` (Rodrigues)."""
    x, y, z = axis
    c, s, C = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def mat_vec(R, v):
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def mat_t_vec(R, v):
    return [sum(R[k][i] * v[k] for k in range(3)) for i in range(3)]


def unit(rng):
    while True:
        v = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(a * a for a in v))
        if n > 1e-3:
            return [a / n for a in v]


def theta_u_deg(axis, angle):
    return [math.degrees(angle) * a for a in axis]


def project(K, X):
    au, av, auv, u0, v0 = K
    x, y = X[0] / X[2], X[1] / X[2]
    return au * x + auv * y + u0, av * y + v0


def visible(K, pts):
    for X in pts:
        if X[2] < 0.05:
            return False
        u, v = project(K, X)
        if not (MARGIN_PX <= u <= WIDTH - MARGIN_PX and MARGIN_PX <= v <= HEIGHT - MARGIN_PX):
            return False
    return True


def f(x):
    return repr(float(x))


def vec(v):
    return "[" + ", ".join(f(a) for a in v) + "]"


def make_scenario(seed, index):
    """One random scenario as YAML text, or None when 200 draws gave no pose that sees every point."""
    rng = random.Random(f"{seed}/{index}")
    n = rng.randint(4, 12)
    planar = rng.random() < 0.5
    size = rng.uniform(0.1, 0.3)
    while True:
        pts = [[rng.uniform(-size / 2, size / 2), rng.uniform(-size / 2, size / 2),
                0.0 if planar else rng.uniform(-size / 3, size / 3)] for _ in range(n)]
        dmin = min(math.dist(a, b) for i, a in enumerate(pts) for b in pts[i + 1:])
        if dmin > size / 10:
            break
    au = rng.uniform(400, 1200)
    K = (au, au * rng.uniform(0.85, 1.15), au * rng.uniform(-0.05, 0.05), rng.uniform(280, 360),
         rng.uniform(200, 280))
    for _ in range(200):
        axis_d, ang_d = unit(rng), math.radians(rng.uniform(0, 30))
        R_d = rot(axis_d, ang_d)
        t_d = [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.4, 1.0)]
        des = [[a + b for a, b in zip(mat_vec(R_d, X), t_d)] for X in pts]
        if not visible(K, des):
            continue
        # The initial camera: any rotation up to 180 deg, the target centre near its optical axis.
        axis_i, ang_i = unit(rng), math.radians(rng.uniform(0, 180))
        R_i = rot(axis_i, ang_i)
        c = [sum(X[k] for X in des) / n for k in range(3)]
        o = [rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(0.4, 1.0)]
        t_i = [a - b for a, b in zip(c, mat_vec(R_i, o))]
        ini = [mat_t_vec(R_i, [a - b for a, b in zip(X, t_i)]) for X in des]
        if visible(K, ini):
            break
    else:
        return None
    lines = [f"name: soak_s{seed}_i{index}",
             f'description: "scripts/soak.py --seed {seed}, case {index}"',
             "camera:", f"  width_px: {WIDTH}", f"  height_px: {HEIGHT}",
             f"  intrinsics: {{au: {f(K[0])}, av: {f(K[1])}, auv: {f(K[2])}, u0: {f(K[3])}, v0: {f(K[4])}}}"]
    if rng.random() < 0.5:
        e = {k: rng.uniform(-15, 15) for k in ("au", "av", "u0", "v0")}
        lines += ["estimated_camera:", "  errors_percent: {" + ", ".join(f"{k}: {f(v)}" for k, v in e.items()) + "}"]
    known = rng.random() < 0.75
    lines += ["target:", "  kind: points", "  points_m: [" + ", ".join(vec(X) for X in pts) + "]"]
    if not known:
        lines += ["  known: false", f"  d_hat_m: {f(rng.choice([0.0, rng.uniform(0.3, 1.5)]))}"]
        if not planar:
            lines.append("  plane_points: [1, 2, 3]")
    lines += ["desired:", f"  translation_m: {vec(t_d)}", f"  theta_u_deg: {vec(theta_u_deg(axis_d, ang_d))}",
              "initial:", "  frame: camera_in_desired", f"  translation_m: {vec(t_i)}",
              f"  theta_u_deg: {vec(theta_u_deg(axis_i, ang_i))}"]
    arm = rng.choice(["none", "viper850", "afma6"])
    if arm == "viper850":
        q0, lo, hi = [0.48, 0.12, 3.49, 0.91, -1.43, 3.56], [-2.96, -3.31, -0.50, -3.31, -2.09, -6.28], \
            [2.96, 0.78, 4.46, 3.31, 2.09, 6.28]
    elif arm == "afma6":
        q0, lo, hi = [0.0, 0.0, 0.0, 0.0, math.pi / 4, 0.0], [-0.65, -0.60, -0.50, -2.73, -0.10, -1.59], \
            [0.70, 0.52, 0.46, 2.73, 2.48, 1.59]
    if arm != "none":
        q = [min(max(a + rng.uniform(-0.1, 0.1), l + 1e-3), h - 1e-3) for a, l, h in zip(q0, lo, hi)]
        lines += ["robot:", f"  model: {arm}", f"  q_initial_rad: {vec(q)}"]
    lines += ["planner:", "  max_time_s: 2", "control:", f"  gain: {f(rng.uniform(0.5, 5.0))}", "  period_s: 0.04"]
    sigma = rng.choice([0.0, 0.0, rng.uniform(0.1, 1.0)])
    lines += ["noise:", f"  sigma_px: {f(sigma)}", f"  seed: {index + 1}", "stop:", "  convergence_px: 0.5",
              "  extra_time_s: 10"]
    return "\n".join(lines) + "\n", sigma


NONFINITE = re.compile(r"(?i)(?<![a-z_])(nan|[+-]?inf(inity)?)(?![a-z_])")


def nonfinite_in(path):
    if not os.path.exists(path):
        return False
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            if NONFINITE.search(line.split(",", 1)[-1] if path.endswith(".csv") else line):
                return True
    return False


def run_one(vsplan, scen_path, planner, out_dir, timeout_s, sigma):
    cmd = [vsplan, "run", scen_path, "--planner", planner, "--out", out_dir]
    res = {"cmd": cmd, "kind": "ok", "status": None, "detail": ""}
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout_s, text=True,
                           errors="replace")
    except subprocess.TimeoutExpired:
        res["kind"] = "hang"
        res["detail"] = f"no exit within {timeout_s} s"
        return res
    if p.returncode == 2:
        res["kind"] = "refused"
        msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
        reason = msg.split(".yaml: ", 1)[-1]  # the reason, without "vsplan: FILE.yaml: "
        res["detail"] = re.sub(r"[-+]?\d[\d.e+-]*", "#", reason)[:100]
        return res
    if p.returncode not in (0, 1):
        res["kind"] = "crash"
        res["detail"] = f"exit {p.returncode}: " + (p.stderr.strip().splitlines() or [""])[-1][:200]
        return res
    try:
        with open(os.path.join(out_dir, "summary.json"), encoding="utf-8") as fh:
            s = json.load(fh)
    except (OSError, ValueError) as e:
        res["kind"] = "crash"
        res["detail"] = f"exit {p.returncode}, no readable summary.json ({e})"
        return res
    res["status"] = s.get("status")
    bad = [k for k, v in s.items() if isinstance(v, float) and not math.isfinite(v)]
    if bad or any(nonfinite_in(os.path.join(out_dir, n)) for n in ("summary.json", "trajectory.csv", "plan.csv")):
        res["kind"] = "nonfinite"
        res["detail"] = "NaN/Inf in " + (", ".join(bad) if bad else "the CSV output")
        return res
    if s.get("status") == "success":
        margin, final = s.get("tracked_min_margin_px"), s.get("final_error_px")
        limit = 0.5 + 5.0 * sigma  # the success tolerance of core/sim.h: convergence_px + NoiseAllowancePx (5 sigma)
        if margin is not None and margin < 0:
            res["kind"] = "violated"
            res["detail"] = f"success with tracked_min_margin_px = {margin:.3g}"
        elif final is not None and final > limit:
            res["kind"] = "violated"
            res["detail"] = f"success with final_error_px = {final:.4g} > {limit:.3g}"
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vsplan", default="build/vsplan")
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--out", default="soak-out")
    ap.add_argument("--planners", default="", help="comma-separated (default: every registered planner)")
    a = ap.parse_args()
    planners = [p for p in a.planners.split(",") if p] or subprocess.run(
        [a.vsplan, "list", "planners"], stdout=subprocess.PIPE, text=True, check=True).stdout.split()
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(os.path.join(a.out, "scenarios"))
    os.makedirs(os.path.join(a.out, "failures"))
    jobs, skipped = [], 0
    for i in range(a.n):
        made = make_scenario(a.seed, i)
        if made is None:
            skipped += 1
            continue
        text, sigma = made
        path = os.path.join(a.out, "scenarios", f"case{i:05d}.yaml")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
        for p in planners:
            jobs.append((i, p, path, sigma))
    table = collections.OrderedDict((p, collections.Counter()) for p in planners)
    refusals, failures = collections.Counter(), []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(run_one, a.vsplan, path, p, os.path.join(a.out, "runs", f"case{i:05d}", p), a.timeout,
                          sigma): (i, p, path) for i, p, path, sigma in jobs}
        for fut in concurrent.futures.as_completed(futs):
            i, p, path = futs[fut]
            r = fut.result()
            c = table[p]
            c["runs"] += 1
            c[r["kind"]] += 1
            if r["kind"] in ("ok", "violated", "nonfinite") and r["status"]:
                c["status:" + r["status"]] += 1
            if r["kind"] == "refused":
                refusals[r["detail"]] += 1
            if r["kind"] in ("crash", "hang", "nonfinite", "violated"):
                failures.append((i, p, r))
                dst = os.path.join(a.out, "failures", f"case{i:05d}-{p}")
                os.makedirs(dst, exist_ok=True)
                shutil.copyfile(path, os.path.join(dst, "scenario.yaml"))
                with open(os.path.join(dst, "README"), "w", encoding="utf-8") as fh:
                    fh.write(f"{r['kind']}: {r['detail']}\n" + " ".join(r["cmd"]) + "\n")
    shutil.rmtree(os.path.join(a.out, "runs"), ignore_errors=True)
    cols = ["crash", "hang", "nonfinite", "violated"]
    print(f"soak: {a.n} scenarios (seed {a.seed}; {skipped} without a visible draw), {len(jobs)} runs, "
          f"timeout {a.timeout:g} s, success threshold stop.convergence_px + 5 noise.sigma_px (NoiseAllowancePx)")
    print()
    print("| planner | runs | success | other status | refused (exit 2) | crashes | hangs | NaN/Inf | violated |")
    print("|---|---|---|---|---|---|---|---|---|")
    tot = collections.Counter()
    for p, c in table.items():
        ok = c["status:success"]
        other = sum(v for k, v in c.items() if k.startswith("status:")) - ok
        row = [c["runs"], ok, other, c["refused"]] + [c[k] for k in cols]
        tot.update(dict(zip(["runs", "success", "other", "refused"] + cols, row)))
        print(f"| {p} | " + " | ".join(str(x) for x in row) + " |")
    print("| **all** | " + " | ".join(str(tot[k]) for k in ["runs", "success", "other", "refused"] + cols) + " |")
    statuses = collections.Counter()
    for c in table.values():
        statuses.update({k[7:]: v for k, v in c.items() if k.startswith("status:")})
    print()
    print("statuses: " + ", ".join(f"{k} {v}" for k, v in statuses.most_common()))
    if refusals:
        print("refused, by reason (numbers as #): " +
              "; ".join(f"{v} x {k}" for k, v in refusals.most_common(8)))
    for i, p, r in sorted(failures)[:30]:
        print(f"  case {i} {p}: {r['kind']}: {r['detail']}")
    if failures:
        print(f"reproducers: {os.path.join(a.out, 'failures')}/")
    return 1 if any(tot[k] for k in ("crash", "hang", "nonfinite", "violated")) else 0


if __name__ == "__main__":
    sys.exit(main())
