#!/usr/bin/env bash
# Configures and builds dcgplan (Release) into build/ with all tests and benchmarks.
# A unity build (CMake compiles the sources of a target in batches, as one file each): the heavy
# headers' templates (Eigen, CLI11, HDF5, Catch2) are then compiled once per batch instead of once
# per file, which about halves a build from scratch. Pass -DCMAKE_UNITY_BUILD=OFF to rebuild one
# changed file on its own instead of its batch.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON "$@"
cmake --build build --parallel "$(nproc)"
