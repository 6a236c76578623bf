#!/usr/bin/env bash
# Configures and builds vsplan (Release) in build/ with two jobs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j2 2>&1 | tail -n 40
