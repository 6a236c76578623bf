#!/usr/bin/env bash
# Configures and builds vsplan (Release) in build/ with two jobs. Shows CMake's progress lines (and every
# warning or error) as the build goes; the whole output is in build.log, and its end is printed on a failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
echo "build: configuring build/ (Release)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
echo "build: compiling with 2 jobs (full log: build.log)"
start=$SECONDS
set +e
cmake --build build -j2 2>&1 | tee -a build.log | grep --line-buffered -E '^\[ *[0-9]+%\]|warning:|error:'
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "build: FAILED (exit $status); the end of build.log:"
  tail -n 60 build.log
  exit 1
fi
echo "build: done in $((SECONDS - start)) s"
