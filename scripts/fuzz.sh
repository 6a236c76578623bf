#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang-14 (build-fuzz/, CMake option VSPLAN_FUZZ: only the
# libraries they need) and runs each for SECONDS (default 600; scripts/test.sh runs 60). The seed corpus is
# made from the shipped files (scripts/fuzz_seeds.py); what a run finds new is kept in build-fuzz/corpus/,
# the crashing inputs of the last run in build-fuzz/crashes/TARGET/. Exit status 1 when a target found a
# crash, a sanitizer finding, a leak or a hang. Every rejected input must give a one-line message (VSPLAN_FUZZ_ONE_LINE=0: not checked). The
# mutation seed is fixed (VSPLAN_FUZZ_SEED, default 1), so that a run explores the same inputs on every machine
# up to its time limit.
#   usage: bash scripts/fuzz.sh [SECONDS] [TARGET...]     (targets: scenario set suite)
set -euo pipefail
cd "$(dirname "$0")/.."
dur=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario set suite)
CXX_FUZZ=${CXX_FUZZ:-clang++-14}
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1" -DVSPLAN_FUZZ=ON -DVSPLAN_BUILD_TESTS=OFF \
  -DVSPLAN_BUILD_BENCHMARKS=OFF > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
cmake --build build-fuzz -j2 --target "${targets[@]/#/fuzz_}" >> build-fuzz.log 2>&1 ||
  { tail -n 60 build-fuzz.log; exit 1; }
python3 scripts/fuzz_seeds.py . build-fuzz/seeds
failed=0
for t in "${targets[@]}"; do
  rm -rf "build-fuzz/crashes/$t"
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
  log="build-fuzz/fuzz_$t.log"
  set +e
  # -timeout: one input taking longer than 30 s is a hang, reported like a crash.
  "build-fuzz/tests/fuzz/fuzz_$t" -max_total_time="$dur" -seed="${VSPLAN_FUZZ_SEED:-1}" -timeout=30 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/crashes/$t/" "build-fuzz/corpus/$t" "build-fuzz/seeds/$t" > "$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  found=$(find "build-fuzz/crashes/$t" -type f | wc -l)
  echo "fuzz: $t: ${execs:-?} executions in $dur s, exit $rc, $found crashing input(s) in build-fuzz/crashes/$t/"
  if [ "$rc" -ne 0 ]; then
    failed=1
    grep -a -m 20 -E "ERROR|runtime error|fuzz:|SUMMARY|Test unit written" "$log" || tail -n 30 "$log"
  fi
done
exit $failed
