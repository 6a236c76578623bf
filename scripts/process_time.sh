#!/usr/bin/env bash
# Whole-process time of one run against the start-up of the same binary and an empty process (issue 13):
#   bash scripts/process_time.sh [VSPLAN_BINARY] [REPEATS] [SCENARIO]
# Interleaves, REPEATS times (default 30), `vsplan run SCENARIO --out D`, `vsplan list planners` and /bin/true,
# so that the three see the same load, and prints for each the median wall time with its min and max, the
# ratios of the medians, the dynamic loader's relocation counts (LD_DEBUG=statistics) and the number of
# shared libraries (ldd). Also the load (uptime) before and after: on a loaded machine the wall times stretch.
set -euo pipefail
cd "$(dirname "$0")/.."
VS=$(realpath "${1:-build/vsplan}")
N=${2:-30}
SCENARIO=${3:-bench/scenarios/paper/known_planar.yaml}
T=$(mktemp -d /tmp/vsplan-ptime.XXXXXX)
trap 'rm -rf "$T"' EXIT
echo "load before: $(uptime)"
"$VS" run "$SCENARIO" --out "$T/warm" > /dev/null 2>&1  # page cache warm
# Each process is timed from posix_spawn to wait4: wall time, and CPU time (user + sys, from the rusage of wait4, in
# microseconds), which a loaded machine stretches much less than the wall time.
python3 - "$VS" "$SCENARIO" "$T" "$N" <<'PY'
import os, sys, time, statistics
vs, scenario, tmp, n = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
def timed(argv):
    t = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ, file_actions=[
        (os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0), (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)])
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t
    assert os.waitstatus_to_exitcode(status) == 0, argv
    return 1e3 * wall, 1e3 * (ru.ru_utime + ru.ru_stime)
runs = {"run": [], "list": [], "true": []}
for i in range(n):
    out = f"{tmp}/out{i}"
    runs["run"].append(timed([vs, "run", scenario, "--out", out]))
    runs["list"].append(timed([vs, "list", "planners"]))
    runs["true"].append(timed(["/bin/true"]))
    os.system(f"rm -rf '{out}'")
med = {}
for k, v in runs.items():
    w = [x[0] for x in v]; c = [x[1] for x in v]
    med[k] = (statistics.median(w), statistics.median(c))
    print(f"{k:5s} wall median {med[k][0]:8.2f} ms (min {min(w):7.2f}, max {max(w):7.2f})   "
          f"CPU median {med[k][1]:8.2f} ms (min {min(c):7.2f}, max {max(c):7.2f})   n = {len(v)}")
for i, what in ((0, "wall"), (1, "CPU")):
    r, l, t = med["run"][i], med["list"][i], med["true"][i]
    print(f"ratios of the {what} medians: run / list = {r / l:.2f}, run / true = {r / t:.1f}, list / true = {l / t:.1f}")
PY
echo "load after:  $(uptime)"
echo "shared libraries (ldd): $(ldd "$VS" | grep -c '=>\|ld-linux')"
LD_DEBUG=statistics "$VS" list planners 2>&1 >/dev/null |
  awk '/number of relocations:/ && !r {r = $NF} /relocations from cache:/ && !c {c = $NF}
       /relative relocations:/ && !rr {rr = $NF} /final number of relocations:/ {f = $NF}
       END {printf "relocations at start-up (LD_DEBUG=statistics, list planners): %s symbol (%s from cache), %s relative; final %s\n", r, c, rr, f}'
LD_DEBUG=statistics "$VS" run "$SCENARIO" --out "$T/reloc" 2>&1 >/dev/null |
  awk '/final number of relocations:/ {f = $NF} END {printf "final relocations (run, after any dlopen): %s\n", f}'
