#!/usr/bin/env bash
# The test command of the README: installs what is missing, builds (Release) and runs every test, then the
# checking passes (docs/testing.md): the whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# built with -march=native (scripts/sanitize.sh, build-san/), and each libFuzzer target for 60 s
# (scripts/fuzz.sh, build-fuzz/). VSPLAN_RELEASE_TESTS_ONLY=1 stops after the Release tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600
# Scale-out, for real: a private single-node Slurm cluster and the GNU parallel recipe (each skipped, with the
# reason printed, where its packages cannot be installed).
bash scripts/slurm_test.sh build/vsplan
bash scripts/parallel_test.sh build/vsplan
if [ "${VSPLAN_RELEASE_TESTS_ONLY:-0}" = 1 ]; then exit 0; fi
bash scripts/sanitize.sh
bash scripts/fuzz.sh 60
