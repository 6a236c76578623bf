#!/usr/bin/env bash
# The sanitizer pass of CI (scripts/test.sh runs it after the Release tests; docs/testing.md): the whole
# ctest suite built in build-san/ with AddressSanitizer (and LeakSanitizer), UndefinedBehaviorSanitizer and
# float-cast-overflow, every finding fatal (CMake option VSPLAN_SANITIZE), at -O2 with assertions (no
# NDEBUG, so Eigen's bound and size checks are on too) and with -march=native: one extra build covers both the
# sanitizers and the OMPL planners under flags other than the default x86-64 ones (issue 10: with
# -march=native Eigen's alignment differs from the system libompl's, see CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
cmake -S . -B build-san -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1" \
  -DCMAKE_CXX_FLAGS=-march=native -DVSPLAN_SANITIZE=ON -DVSPLAN_BUILD_BENCHMARKS=OFF > build-san.log 2>&1 ||
  { cat build-san.log; exit 1; }
cmake --build build-san -j2 >> build-san.log 2>&1 || { tail -n 60 build-san.log; exit 1; }
built=$SECONDS
# detect_stack_use_after_return (off by default) triples the run time; set ASAN_OPTIONS to add it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Tests whose assertions are on what a planner achieves within a time budget (NLopt and OMPL solves, the
# time-limit conformance checks, determinism that holds when no budget is hit): the sanitized code runs more
# than ten times slower than Release, so those assertions belong to the Release run. Here they run for the
# sanitizers' findings only: they fail this pass on an ASan/UBSan/LSan report or a crash, not on an assertion.
budget='HonoursAShortTimeLimit|SolvesThePaperScenarios.*/(nlopt|ompl)_|SameInputSamePath/(nlopt|ompl)_'
budget+='|NloptPlanner\.(IsDeterministic|RepairRound)|NloptScenario\.'
ctest --test-dir build-san --output-on-failure -j2 --timeout 1200 -E "$budget"
log=build-san/budget_tests.log
ctest --test-dir build-san -j2 --timeout 1200 -R "$budget" --output-on-failure > "$log" 2>&1 || true
n=$(grep -cE '^ *[0-9]+/[0-9]+ Test +#' "$log" || true)
if grep -aE 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:|Sanitizer:DEADLYSIGNAL|\*\*\*(Exception|Timeout)' "$log"; then
  echo "sanitize: a budget test failed under the sanitizers (above; full output in $log)"
  exit 1
fi
echo "sanitize: $n budget tests ran without a sanitizer finding ($log)"
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
