#!/usr/bin/env bash
# Issue 13: the vsplan executable loads none of the heavy libraries at start-up (OMPL, Boost, OpenCV, Ceres,
# glog, TBB, OpenMP...): the OMPL and NLopt planners and the estimators are modules loaded on first use
# (core/plugin.h), and no imported package's flags (e.g. ViSP's -fopenmp) may reach our targets. Fails naming
# each library of `ldd BINARY` that matches.
# usage: startup_libraries_test.sh BINARY
set -euo pipefail
bin=$1
heavy='libompl|libboost|libopencv|libceres|libglog|libgflags|libtbb|libgomp|libGLX|liblapack|libblas|libcholmod|libvisp'
found=$(ldd "$bin" | grep -E "$heavy" || true)
if [ -n "$found" ]; then
  echo "$bin loads at start-up:"
  echo "$found"
  exit 1
fi
echo "$bin: $(ldd "$bin" | grep -c '=>') shared libraries at start-up, none of the heavy ones"
