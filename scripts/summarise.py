#!/usr/bin/env python3
"""Collects every summary.json under a results folder into one Markdown table (stdout)."""
import json
import pathlib
import sys

COLUMNS = ["status", "planned_min_margin_px", "tracked_min_margin_px", "planned_min_joint_margin",
           "tracked_min_joint_margin", "max_tracking_error_px", "final_error_px", "max_line_deviation_px",
           "camera_path_length_m", "straightness", "n_poses", "plan_time_ms"]


def fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def main(root):
    rows = []
    for path in sorted(pathlib.Path(root).glob("*/*/summary.json")):
        s = json.loads(path.read_text())
        rows.append([path.parent.parent.name, path.parent.name] + [fmt(s.get(c)) for c in COLUMNS])
    print("| scenario | run | " + " | ".join(COLUMNS) + " |")
    print("|" + "---|" * (len(COLUMNS) + 2))
    for r in rows:
        print("| " + " | ".join(r) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/paper")
