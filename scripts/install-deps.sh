#!/usr/bin/env bash
# Installs every build, test and analysis dependency of dcgplan from Debian 12's packages, and the
# Khronos glTF validator (npm, pinned) into .tools/node for the viewer's test.
# Idempotent: packages already present are left alone. Uses sudo when not run as root.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libbullet-dev liburdfdom-dev liburdfdom-headers-dev libtinyxml-dev libassimp-dev libyaml-cpp-dev
  libcli11-dev libspdlog-dev libfmt-dev libhdf5-dev hdf5-tools libvalijson-dev nlohmann-json3-dev libompl-dev libmujoco-dev
  # the second verifier (verify --independent): KDL, kdl_parser, FCL
  liborocos-kdl-dev libkdl-parser-dev libfcl-dev
  # tests and benchmarks
  catch2 libbenchmark-dev
  # fuzzing (clang with libFuzzer's runtime) and readable sanitizer stacks
  clang libclang-rt-14-dev llvm
  # the C++ style check (.clang-format; tests/scripts/format_check.sh)
  clang-format
  # the viewer page (three.js is embedded from here) and its browser test
  libjs-three chromium nodejs python3-pil
  # sweeps and offline analysis (pandas: the examples of docs/result-format.md and docs/python.md)
  python3 python3-h5py python3-numpy python3-matplotlib python3-yaml python3-pandas parallel
  # the Python module (pybind11) and its tests
  pybind11-dev python3-dev python3-pytest
  # the mode graph drawn as the docs show it (dcgplan modes --dot | dot)
  graphviz
  # a single-node Slurm cluster for the round-trip test of bench.sh --slurm
  slurm-wlm munge
)

# The glTF validator for the viewer's test (tests/scripts/viewer_browser.sh), pinned, local to the
# checkout (git-ignored); needs npm, so it runs after the packages.
gltf_validator=gltf-validator@2.0.0-dev.3.10
tools=$(cd "$(dirname "$0")/.." && pwd)/.tools/node
install_validator() {
  if [ -f "$tools/node_modules/gltf-validator/package.json" ] &&
     grep -q "\"version\": \"${gltf_validator#*@}\"" "$tools/node_modules/gltf-validator/package.json"; then
    echo "install-deps: $gltf_validator is installed"
    return
  fi
  mkdir -p "$tools"
  npm install --prefix "$tools" --save-exact --no-audit --no-fund "$gltf_validator"
}

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
# Debian's nodejs comes without npm (package npm); other builds of nodejs bring their own.
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  install_validator
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_validator
