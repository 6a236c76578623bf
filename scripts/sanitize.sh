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
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir build-san --output-on-failure -j2 --timeout 1200
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
