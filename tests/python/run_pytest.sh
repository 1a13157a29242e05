#!/usr/bin/env bash
# run_pytest.sh PYTHON MODULE_DIR MODULE_BUILT TESTS_DIR WORK_DIR: the Python module's pytest suite
# with the module of the build tree first on PYTHONPATH. Exit 77 (skipped) when a prerequisite is
# missing, 1 under CI=true: a missing prerequisite never passes in CI.
set -euo pipefail
[[ $# -eq 5 ]] || { echo "usage: run_pytest.sh PYTHON MODULE_DIR MODULE_BUILT TESTS_DIR WORK_DIR" >&2; exit 2; }
python=$1 module_dir=$2 module_built=$3 tests=$4 work=$5

missing() {
  if [[ ${CI:-} == true ]]; then
    echo "FAIL: $* (a prerequisite is missing; under CI=true that fails)" >&2
    exit 1
  fi
  echo "SKIP: $*" >&2
  exit 77
}
[[ -n $python && -x $python ]] || missing "no Python with numpy and h5py (DCGPLAN_PYTHON; Debian: python3-numpy python3-h5py)"
[[ $module_built == true ]] || missing "the Python module was not built (Debian: pybind11-dev python3-dev; see the CMake configure output)"
"$python" -c 'import pytest' 2>/dev/null || missing "$python has no pytest (Debian: python3-pytest)"

rm -rf "$work"
mkdir -p "$work"
cd "$work"
export DCGPLAN_PYTHON_MODULE_DIR=$module_dir
PYTHONPATH=$module_dir${PYTHONPATH:+:$PYTHONPATH} exec "$python" -m pytest "$tests" -q -p no:cacheprovider
