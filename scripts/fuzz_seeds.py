#!/usr/bin/env python3
"""Seed corpora of the libFuzzer targets (tests/fuzz/), made from the shipped files (scripts/fuzz.sh calls it).

usage: fuzz_seeds.py SOURCE_DIR OUT_DIR
  OUT_DIR/scenario/  every bench/scenarios/**/*.yaml, as it is
  OUT_DIR/suite/     every bench/suites/*.yaml, as it is
  OUT_DIR/set/       `--set` lines: one file per shipped scenario with each of its leaf keys as
                     `key.path=value` (the flow maps and lists of the file kept as YAML values), and one file
                     per suite variant with its `set:` overrides.
No YAML library: the shipped files use block maps, one `key: value` per line, and flow values; a line that is
not of that form (a list item) is skipped.
"""
import os
import re
import shutil
import sys


def split_flow_map(body):
    """'a: 1, b: [1, 2], c: {d: 3}' -> [('a', '1'), ('b', '[1, 2]'), ('c', '{d: 3}')] (top-level commas)."""
    items, depth, cur = [], 0, ""
    for ch in body:
        if ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        items.append(cur)
    out = []
    for it in items:
        if ":" in it:
            k, v = it.split(":", 1)
            out.append((k.strip(), v.strip()))
    return out


def leaf_overrides(text):
    """Block-map leaves of a YAML file as 'a.b.c=value' lines."""
    lines, stack = [], []  # stack of (indent, key)
    for raw in text.splitlines():
        line = re.sub(r"\s+#.*$", "", raw) if not raw.lstrip().startswith("#") else ""
        if not line.strip() or line.lstrip().startswith("- "):
            continue
        indent = len(line) - len(line.lstrip())
        m = re.match(r"\s*([A-Za-z0-9_]+):\s*(.*)$", line)
        if not m:
            continue
        key, value = m.group(1), m.group(2).strip()
        while stack and stack[-1][0] >= indent:
            stack.pop()
        path = ".".join([k for _, k in stack] + [key])
        if value == "":
            stack.append((indent, key))
        else:
            lines.append(f"{path}={value}")
    return lines


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    for sub in ("scenario", "suite", "set"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    scen_dir = os.path.join(src, "bench", "scenarios")
    for root, _, files in sorted(os.walk(scen_dir)):
        for f in sorted(files):
            if not f.endswith(".yaml"):
                continue
            p = os.path.join(root, f)
            stem = os.path.relpath(p, scen_dir).replace(os.sep, "_")[:-5]
            shutil.copyfile(p, os.path.join(out, "scenario", stem + ".yaml"))
            with open(p, encoding="utf-8") as fh:
                leaves = leaf_overrides(fh.read())
            with open(os.path.join(out, "set", stem + ".txt"), "w", encoding="utf-8") as fh:
                fh.write("\n".join(leaves) + "\n")
    suite_dir = os.path.join(src, "bench", "suites")
    for f in sorted(os.listdir(suite_dir)):
        if not f.endswith(".yaml"):
            continue
        p = os.path.join(suite_dir, f)
        shutil.copyfile(p, os.path.join(out, "suite", f))
        with open(p, encoding="utf-8") as fh:
            for n, line in enumerate(fh):
                m = re.match(r"\s*set:\s*\{(.*)\}\s*$", line)
                if m:
                    sets = [f"{k}={v}" for k, v in split_flow_map(m.group(1))]
                    with open(os.path.join(out, "set", f"{f[:-5]}_variant{n}.txt"), "w", encoding="utf-8") as o:
                        o.write("\n".join(sets) + "\n")
    counts = {sub: len(os.listdir(os.path.join(out, sub))) for sub in ("scenario", "suite", "set")}
    print("fuzz seeds: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + f" files in {out}")


if __name__ == "__main__":
    main()
