#!/usr/bin/env bash
# Issue 10: none of our binaries exports an Eigen template instance. The system libompl.so calls its own weak
# Eigen instances through the PLT; an exported copy of ours, compiled with other flags (-march=native, ASan),
# would take those calls over and OMPL would free its matrices with our allocator (CMakeLists.txt, visibility).
# usage: exported_symbols_test.sh BINARY...
set -euo pipefail
status=0
for bin in "$@"; do
  # Defined dynamic symbols only (nm -D --defined-only): what the dynamic linker could bind another library to.
  n=$(nm -DC --defined-only "$bin" | grep -c 'Eigen::' || true)
  if [ "$n" -ne 0 ]; then
    echo "$bin exports $n Eigen symbols, e.g.:"
    nm -DC --defined-only "$bin" | grep 'Eigen::' | head -n 5
    status=1
  else
    echo "$bin: no Eigen symbol exported"
  fi
done
exit $status
