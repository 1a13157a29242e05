#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite through ctest.
#
#   scripts/test.sh                               the Release build in build/, every test
#   scripts/test.sh --sanitize address,undefined  ASan + UBSan build in build-asan-ubsan/, every test
#                                                 but the generality runs
#   scripts/test.sh --sanitize thread             TSan build in build-tsan/, the planner tests (threads)
#
# A sanitizer build writes every report to a file as well (the tests that run dcgplan and expect a
# non-zero exit code would not notice a report otherwise); any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --sanitize) [[ $# -ge 2 ]] || { echo "test.sh: --sanitize needs a value" >&2; exit 2; }; sanitize=$2; shift 2 ;;
    --sanitize=*) sanitize=${1#--sanitize=}; shift ;;
    -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

scripts/install-deps.sh

if [[ -z $sanitize ]]; then
  scripts/build.sh
  ctest --test-dir build --output-on-failure --parallel "$(nproc)"
  exit 0
fi

case $sanitize in
  address,undefined | undefined,address) dir=build-asan-ubsan ;;
  address) dir=build-asan ;;
  undefined) dir=build-ubsan ;;
  thread) dir=build-tsan ;;
  *) echo "test.sh: --sanitize wants address,undefined or thread (or address, undefined), not '$sanitize'" >&2; exit 2 ;;
esac

# -O1: fast enough for the planner tests, still precise stacks; -g1: file:line in reports at a
# fraction of full debug info's build time. Assertions stay on (no NDEBUG), and libstdc++'s
# bounds checks with them.
flags="-fsanitize=$sanitize -fno-omit-frame-pointer -fno-sanitize-recover=all -O1 -g1"
[[ $sanitize == thread ]] || flags+=" -D_GLIBCXX_ASSERTIONS"
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
  -DCMAKE_CXX_FLAGS_SANITIZE="$flags" -DCMAKE_C_FLAGS_SANITIZE="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="-fsanitize=$sanitize" -DCMAKE_SHARED_LINKER_FLAGS_SANITIZE="-fsanitize=$sanitize" \
  -DDCGPLAN_BUILD_BENCHMARKS=OFF
# The five generality runs are left out: whole plans of the suite's harder scenarios, minutes
# each under a sanitizer, through the same code as test_planning and cli:run.
selection=(-E '^generality:') targets=()
if [[ $sanitize == thread ]]; then
  # The planner tests: four of them search with two threads (PlannerOptions::threads 2), one of
  # them stopped from another thread. Only their executable is built.
  selection=(-R '^test_planning:')
  targets=(--target test_planning)
fi
cmake --build "$dir" --parallel "$(nproc)" "${targets[@]}"

reports=$PWD/$dir/sanitizer-reports
rm -rf "$reports"
mkdir -p "$reports"
supp=$PWD/tests/sanitizers
# exitcode 66: a report is never mistaken for dcgplan's own exit codes (0, 1, 2, 130).
common="exitcode=66:halt_on_error=1:log_path=$reports/report:print_stacktrace=1"
export ASAN_OPTIONS="$common:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export LSAN_OPTIONS="$common:suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="$common"
export TSAN_OPTIONS="$common:second_deadlock_stack=1:suppressions=$supp/tsan.supp:print_suppressions=0"
# The planner tests' time limits, stretched: instrumented code runs several times slower.
export DCGPLAN_TEST_TIME_SCALE=10

rc=0
ctest --test-dir "$dir" --output-on-failure --parallel "$(nproc)" "${selection[@]}" || rc=$?
if compgen -G "$reports/report*" >/dev/null; then
  echo "test.sh: sanitizer reports ($sanitize):" >&2
  for f in "$reports"/report*; do
    echo "==== $f" >&2
    cat "$f" >&2
  done
  exit 1
fi
[[ $rc -eq 0 ]] || exit "$rc"
echo "test.sh: $sanitize: all tests passed, no sanitizer report"
