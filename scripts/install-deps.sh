#!/usr/bin/env bash
# Installs every build, test and analysis dependency of dcgplan from Debian 12's packages.
# Idempotent: packages already present are left alone. Uses sudo when not run as root.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libbullet-dev liburdfdom-dev liburdfdom-headers-dev libassimp-dev libyaml-cpp-dev
  libcli11-dev libspdlog-dev libhdf5-dev hdf5-tools libvalijson-dev nlohmann-json3-dev libompl-dev
  # tests and benchmarks
  catch2 libbenchmark-dev liborocos-kdl-dev libkdl-parser-dev
  # fuzzing (clang with libFuzzer's runtime) and readable sanitizer stacks
  clang libclang-rt-14-dev llvm
  # sweeps and offline analysis (pandas: the examples of docs/result-format.md and docs/python.md)
  python3 python3-h5py python3-numpy python3-matplotlib python3-yaml python3-pandas parallel
  # the Python module (pybind11) and its tests
  pybind11-dev python3-dev python3-pytest
  # the mode graph drawn as the docs show it (dcgplan modes --dot | dot)
  graphviz
  # a single-node Slurm cluster for the round-trip test of bench.sh --slurm
  slurm-wlm munge
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
