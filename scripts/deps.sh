#!/usr/bin/env bash
# Installs the Debian 12 packages vsplan needs, only those missing (root, or sudo when available).
set -euo pipefail
PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev
  libgtest-dev libbenchmark-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libnlopt-cxx-dev libceres-dev libopencv-dev
  ompl-demos   # ompl_benchmark_statistics, used by tests/bench_test.cc to load the ompl_GROUP.log files into SQLite
  clang-14 libfuzzer-14-dev python3   # scripts/fuzz.sh: the libFuzzer targets of tests/fuzz/, their seeds
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
