#!/usr/bin/env bash
# The suite runner's wall time, CPU time, speed-up and peak memory (issue 13):
#   bash scripts/suite_time.sh [VSPLAN_BINARY] [REPEATS] [SUITE...]
# Runs each suite (default bench/suites/perf/random_1k.yaml and random_10k.yaml) with --jobs 1 and --jobs 2,
# interleaved, REPEATS times (default 3), under /usr/bin/time -v, and prints per suite and job count the median
# wall time with min and max, the median CPU time (user + sys), the peak resident memory, and the speed-up
# (median wall at --jobs 1 / at --jobs 2). The load (uptime) is printed before and after: on a loaded machine
# the wall times and the speed-up are not the idle machine's; the CPU times are closer to it.
set -euo pipefail
cd "$(dirname "$0")/.."
VS=$(realpath "${1:-build/vsplan}")
N=${2:-3}
shift $(( $# >= 2 ? 2 : $# ))
SUITES=("$@")
[ ${#SUITES[@]} -gt 0 ] || SUITES=(bench/suites/perf/random_1k.yaml bench/suites/perf/random_10k.yaml)
command -v /usr/bin/time > /dev/null || { echo "suite_time: /usr/bin/time is needed (apt-get install time)"; exit 2; }
T=$(mktemp -d /tmp/vsplan-stime.XXXXXX)
trap 'rm -rf "$T"' EXIT
echo "load before: $(uptime)"
for i in $(seq 1 "$N"); do
  for s in "${SUITES[@]}"; do
    for j in 1 2; do
      key="$(basename "$s" .yaml).j$j"
      /usr/bin/time -v -o "$T/time" "$VS" bench "$s" --out "$T/out" --jobs "$j" > /dev/null 2> "$T/err" ||
        { cat "$T/err"; exit 1; }
      awk -v key="$key" '/Elapsed \(wall clock\)/ {n = split($NF, p, ":"); w = 0; for (k = 1; k <= n; ++k) w = w * 60 + p[k]}
           /User time/ {u = $NF} /System time/ {s = $NF} /Maximum resident/ {m = $NF}
           END {printf "%s %.2f %.2f %d\n", key, w, u + s, m}' "$T/time" >> "$T/all"
      rm -rf "$T/out"
    done
  done
done
echo "load after:  $(uptime)"
awk '{w[$1] = w[$1] " " $2; c[$1] = c[$1] " " $3; m[$1] = ($4 > m[$1]) ? $4 : m[$1]}
  function med(list,   v, n, i, j, t) { n = split(list, v, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (v[j] + 0 < v[i] + 0) { t = v[i]; v[i] = v[j]; v[j] = t }
    lo = v[1]; hi = v[n]; return (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2 }
  END { for (k in w) { mw[k] = med(w[k]); l = lo; h = hi; mc = med(c[k])
      printf "%-16s wall median %7.2f s (min %.2f, max %.2f)  CPU %7.2f s  peak RSS %6.1f MB\n", k, mw[k], l, h, mc, m[k] / 1024 }
    for (k in w) if (k ~ /\.j1$/) { k2 = k; sub(/\.j1$/, ".j2", k2)
      if (k2 in mw) printf "%-16s speed-up --jobs 2 / --jobs 1: %.2f\n", substr(k, 1, length(k) - 3), mw[k] / mw[k2] } }' "$T/all" | sort
