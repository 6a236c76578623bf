#!/usr/bin/env bash
# The test command of the README: installs what is missing, builds (Release) and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600
# Scale-out, for real: a private single-node Slurm cluster and the GNU parallel recipe (each skipped, with the
# reason printed, where its packages cannot be installed).
bash scripts/slurm_test.sh build/vsplan
bash scripts/parallel_test.sh build/vsplan
