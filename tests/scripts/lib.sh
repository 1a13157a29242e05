# shellcheck shell=bash disable=SC2034 # sourced; the variables are for the tests
# Shared by the tests in tests/scripts: sourced as `source lib.sh DCGPLAN SOURCE_DIR WORK_DIR`.
# Sets DCGPLAN (exported, so bench.sh uses the built one), SRC, WORK (emptied), PY, BENCH,
# REPORT, PLOT; defines fail, check, expect_rc, skip.
set -euo pipefail

[[ $# -eq 3 ]] || { echo "usage: TEST.sh DCGPLAN SOURCE_DIR WORK_DIR" >&2; exit 2; }
DCGPLAN=$(realpath "$1")
export DCGPLAN
SRC=$(realpath "$2")
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(realpath "$WORK")
PY=/usr/bin/python3
BENCH=$SRC/scripts/bench.sh
REPORT=$SRC/scripts/report.py
PLOT=$SRC/scripts/plot_result.py
HERE=$SRC/tests/scripts

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# skip REASON: the test cannot run here (exit 77, reported as skipped); under CI=true a missing
# prerequisite is a failure, never a pass.
skip() {
  [[ ${CI:-} != true ]] || fail "$* (a prerequisite is missing; under CI=true that fails)"
  echo "SKIP: $*" >&2
  exit 77
}

# check DESCRIPTION COMMAND...: COMMAND must succeed.
check() {
  local what=$1
  shift
  "$@" || fail "$what"
}

# expect_rc RC COMMAND...: run COMMAND (stdout, stderr into $WORK/last.out, last.err) and
# require exit code RC.
expect_rc() {
  local want=$1 rc=0
  shift
  "$@" >"$WORK/last.out" 2>"$WORK/last.err" || rc=$?
  if [[ $rc -ne $want ]]; then
    echo "--- stdout" >&2; cat "$WORK/last.out" >&2
    echo "--- stderr" >&2; cat "$WORK/last.err" >&2
    fail "exit code $rc, expected $want: $*"
  fi
}

need_python() {
  [[ -x $PY ]] && "$PY" -c 'import numpy, h5py, matplotlib' 2>/dev/null ||
    skip "$PY with numpy, h5py, matplotlib is needed (scripts/install-deps.sh)"
}

need_parallel() {
  command -v parallel >/dev/null 2>&1 || skip "GNU parallel is needed (Debian package parallel)"
}

need_info_csv() {
  "$DCGPLAN" --help 2>/dev/null | grep -qE '^ +info ' || fail "this dcgplan has no 'info' command (bench.sh collects with dcgplan info --csv)"
}
