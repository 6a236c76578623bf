#!/usr/bin/env bash
# Installs vsplan into a scratch prefix, builds examples/planner_plugin against the install, and checks that
# `vsplan --plugin` lists and runs its planner, and that the conformance suite (conformance_test and the
# installed `vsplan conformance`) passes on it.
# usage: plugin_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src/examples/planner_plugin" -B "$work/plugin" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/plugin" -j1 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
lib="$work/plugin/libvsplan_example_planner.so"
vs="$work/prefix/bin/vsplan"
# Issue 13: the installed vsplan loads its own modules, from ../lib/vsplan beside it (not the build tree's).
for m in ompl nlopt estimators; do
  [ -f "$work/prefix/lib/vsplan/libvsplan_$m.so" ] || { echo "module $m not installed"; ls -R "$work/prefix"; exit 1; }
done
sed 's/^  name: potential_field$/  name: ompl_rrtconnect/; s/^  options: {gamma: 1, chi: 1, alpha_px: 40, n_poses: 500}$/  options: {n_poses: 50}/' \
  "$src/bench/scenarios/paper/known_planar.yaml" > "$work/ompl.yaml"
for sc in "$work/ompl.yaml" "$src/bench/scenarios/paper/unknown_planar_correct.yaml"; do
  LD_DEBUG=files "$vs" run "$sc" --out "$work/mod_run" > /dev/null 2> "$work/ld.log" || { tail "$work/ld.log"; exit 1; }
  grep -q "file=$work/prefix/bin/../lib/vsplan/libvsplan_.*\.so .*dynamically loaded" "$work/ld.log" ||
    { echo "the installed vsplan did not load its installed module for $sc"; grep 'file=.*vsplan' "$work/ld.log"; exit 1; }
  grep -q "file=$build/lib/vsplan/" "$work/ld.log" && { echo "the installed vsplan loaded a module of the build tree"; exit 1; }
  rm -rf "$work/mod_run"
done
"$vs" --plugin "$lib" list planners | grep -qx example_slerp || { echo "example_slerp not listed"; exit 1; }
"$vs" list planners | grep -qx example_slerp && { echo "listed without the plugin"; exit 1; }
"$vs" --plugin "$lib" run "$src/bench/scenarios/paper/fig10.yaml" --planner example_slerp --out "$work/run" > /dev/null
grep -q '"status": ' "$work/run/summary.json"
grep -q '"planner": "example_slerp"' "$work/run/summary.json"
# A library that is not a plugin is refused with exit status 2.
set +e
"$vs" --plugin /lib/x86_64-linux-gnu/libc.so.6 list planners 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "non-plugin accepted (rc=$rc)"; exit 1; }
grep -q "not a vsplan plugin" "$work/err"
VSPLAN_PLUGIN="$lib" "$build/tests/conformance_test" --gtest_filter='*example_slerp*' > "$work/conf.log" || { cat "$work/conf.log"; exit 1; }
grep -q "example_slerp" "$work/conf.log" || { echo "conformance did not see the plugin"; exit 1; }
# The installed command line runs the same checks on the plugin's planners only (one line per check, exit 0).
"$vs" --plugin "$lib" conformance > "$work/cli_conf.out" 2> "$work/cli_conf.err" || { cat "$work/cli_conf.out" "$work/cli_conf.err"; exit 1; }
[ "$(wc -l < "$work/cli_conf.out")" -eq 5 ] || { echo "expected 5 check lines"; cat "$work/cli_conf.out"; exit 1; }
[ "$(grep -cE '^(PASS|SKIP) example_slerp ' "$work/cli_conf.out")" -eq 5 ] || { cat "$work/cli_conf.out"; exit 1; }
grep -q '^SKIP example_slerp InfeasibleProblemIsAnHonestFailure: promises no visibility$' "$work/cli_conf.out"
set +e
"$vs" --plugin "$lib" conformance --planner nope > /dev/null 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "unknown --planner: rc=$rc"; exit 1; }
echo "plugin_test: 1 passed, 0 failed"
