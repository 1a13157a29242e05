#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the tests through ctest. What CI runs (.ci/run).
#
#   scripts/test.sh            everything below in turn: the Release suite; the ASan + UBSan suite
#                              in the clang build of scripts/fuzz.sh (build-fuzz/); each fuzz target
#                              for 20 s. About 16 min on 2 cores from a clean clone with a warm
#                              compiler cache (docs/reliability.md, "The CI run").
#   scripts/test.sh --release  the Release build in build/, every test (about 8 min)
#   scripts/test.sh --sanitize address,undefined
#                              g++ ASan + UBSan build in build-asan-ubsan/, every test but the
#                              generality runs
#   scripts/test.sh --sanitize thread
#                              TSan build in build-tsan/, the planner tests (threads)
#
# A sanitizer build writes every report to a file as well (the tests that run dcgplan and expect a
# non-zero exit code would not notice a report otherwise); any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize="" release_only=false
while [[ $# -gt 0 ]]; do
  case $1 in
    --release) release_only=true; shift ;;
    --sanitize) [[ $# -ge 2 ]] || { echo "test.sh: --sanitize needs a value" >&2; exit 2; }; sanitize=$2; shift 2 ;;
    --sanitize=*) sanitize=${1#--sanitize=}; shift ;;
    -h | --help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

# sanitized_suite DIR CTEST_ARGS...: runs ctest in the sanitizer build DIR with every report
# written to DIR/sanitizer-reports; fails on a failed test or on any report.
sanitized_suite() {
  local dir=$1
  shift
  local reports=$PWD/$dir/sanitizer-reports supp=$PWD/tests/sanitizers
  rm -rf "$reports"
  mkdir -p "$reports"
  # exitcode 66: a report is never mistaken for dcgplan's own exit codes (0, 1, 2, 130).
  local common="exitcode=66:halt_on_error=1:log_path=$reports/report:print_stacktrace=1"
  local rc=0
  # DCGPLAN_TEST_TIME_SCALE stretches the planner tests' time limits: instrumented code is slower.
  ASAN_OPTIONS="$common:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1" \
    LSAN_OPTIONS="$common:suppressions=$supp/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="$common" \
    TSAN_OPTIONS="$common:second_deadlock_stack=1:suppressions=$supp/tsan.supp:print_suppressions=0" \
    DCGPLAN_TEST_TIME_SCALE=10 \
    ctest --test-dir "$dir" --output-on-failure --parallel "$(nproc)" "$@" || rc=$?
  if compgen -G "$reports/report*" >/dev/null; then
    echo "test.sh: sanitizer reports ($dir):" >&2
    for f in "$reports"/report*; do
      echo "==== $f" >&2
      cat "$f" >&2
    done
    return 1
  fi
  [[ $rc -eq 0 ]] || return "$rc"
  echo "test.sh: $dir: all tests passed, no sanitizer report"
}

# step NAME COMMAND...: runs one step and says how long it took (the CI log shows where time goes).
step() {
  local name=$1 started=$SECONDS
  shift
  "$@"
  echo "test.sh: $name took $((SECONDS - started)) s"
}

step "installing the dependencies" scripts/install-deps.sh

if [[ -z $sanitize ]]; then
  step "the Release build" scripts/build.sh
  step "the Release suite" ctest --test-dir build --output-on-failure --parallel "$(nproc)"
  $release_only && exit 0
  # The sanitizers over the suite, in the one instrumented build that fuzzing needs anyway (clang:
  # ASan, UBSan and libFuzzer's coverage in all our code). Left out: the generality runs (minutes
  # each instrumented, through the same code as test_planning and cli:run), the two kill -9
  # trials (they test what is on disk after a kill, which instrumentation does not change), the
  # tests of the sweep and report scripts (their dcgplan runs are cli:run's) and the install test
  # (a user's project does not link the sanitizers' runtime). The Python module is not built in
  # instrumented builds (CMake leaves it out: instrumented code does not load into Python), so its
  # tests are not registered there. The browser test of the viewer page is left out too: it plans
  # whole benchmarks with the default time limit and then tests a page in Chromium; the view
  # module's C++ runs under the sanitizers in test_view. So is KPIECE1's one-arm solve (about 4
  # minutes instrumented, a quarter of the suite): KPIECE1 runs under the sanitizers in the
  # fixed-seed test of OMPL's planners, through the same wrappers as the other four.
  step "the instrumented build" scripts/fuzz.sh --build-all 0
  step "the sanitizer suite" sanitized_suite build-fuzz -E '^(generality:|faults:kill-|scripts:|install:|viewer:|test_planning:ompl-kpiece solves)'
  # A fixed seed: the same inputs on every CI run, so a finding comes from a change of the code.
  DCGPLAN_FUZZ_SEED=1 step "fuzzing" scripts/fuzz.sh 20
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
# bounds checks with them. A unity build, as scripts/build.sh.
flags="-fsanitize=$sanitize -fno-omit-frame-pointer -fno-sanitize-recover=all -O1 -g1"
[[ $sanitize == thread ]] || flags+=" -D_GLIBCXX_ASSERTIONS"
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
  -DCMAKE_CXX_FLAGS_SANITIZE="$flags" -DCMAKE_C_FLAGS_SANITIZE="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="-fsanitize=$sanitize" -DCMAKE_SHARED_LINKER_FLAGS_SANITIZE="-fsanitize=$sanitize" \
  -DDCGPLAN_BUILD_BENCHMARKS=OFF -DCMAKE_UNITY_BUILD=ON
# The five generality runs are left out: whole plans of the suite's harder scenarios, minutes
# each under a sanitizer, through the same code as test_planning and cli:run; and the install
# test (a user's project does not link the sanitizers' runtime).
selection=(-E '^(generality:|install:)') targets=()
if [[ $sanitize == thread ]]; then
  # The planner tests: four of them search with two threads (PlannerOptions::threads 2), one of
  # them stopped from another thread. Only their executable is built.
  selection=(-R '^test_planning:')
  targets=(--target test_planning)
fi
cmake --build "$dir" --parallel "$(nproc)" "${targets[@]}"

sanitized_suite "$dir" "${selection[@]}"
