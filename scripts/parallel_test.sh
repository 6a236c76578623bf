#!/usr/bin/env bash
# The GNU parallel recipe of docs/bench.md ("Beyond one machine"), run on this machine:
#   bash scripts/parallel_test.sh [VSPLAN_BINARY] [SUITE]
# 4 shards through `parallel -j 2`, then `vsplan bench merge`, compared with an unsharded --jobs 2 run (timing
# columns aside). Without GNU parallel it tries `apt-get install -y parallel` (root only), else prints why and
# exits 0 (skipped). Called by scripts/test.sh (the README test command).
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
VS=$(realpath "${1:-build/vsplan}")
SUITE=$(realpath "${2:-bench/suites/random.yaml}")
skip() { echo "parallel_test: SKIPPED: $*"; exit 0; }
if ! command -v parallel >/dev/null; then
  [ "$(id -u)" -eq 0 ] || skip "GNU parallel is not installed and this is not root"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends parallel > /tmp/parallel_test_apt.log 2>&1 ||
    skip "apt-get install parallel failed: $(tail -n 1 /tmp/parallel_test_apt.log)"
fi
T=$(mktemp -d /tmp/vsplan-parallel.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$VS" bench "$SUITE" --out "$T/whole" --jobs 2 > /dev/null 2>&1
# The recipe: every shard resumable on its own; one merge at the end.
seq 1 4 | parallel --will-cite -j 2 --halt now,fail=1 \
  "$VS bench $SUITE --out $T/shards/s{} --shard {}/4 --jobs 1 --resume > $T/s{}.log 2>&1"
"$VS" bench merge --out "$T/merged" "$T"/shards/s*
python3 "$REPO/scripts/compare_runs.py" "$T/whole/runs.csv" "$T/merged/runs.csv"
echo "parallel_test: PASSED"
