#!/usr/bin/env bash
# fuzz.sh [--build-all] [SECONDS]: builds the libFuzzer targets (tests/fuzz; clang, ASan + UBSan)
# into build-fuzz/ and runs each for SECONDS (default 60; 0 builds only): scenario text, URDF
# text, edits of a result file. --build-all builds every target of build-fuzz/, the test suite
# too (scripts/test.sh runs it there under the sanitizers). DCGPLAN_FUZZ_SEED=N fixes libFuzzer's
# random seed (default 0: a new one each run). The corpora grow in build-fuzz/corpus/<target>/ from run to run; the seeds come
# from the repository (scenarios, tests/data, the URDFs, tests/fuzz/corpus). Prints executions per
# target; exits 1 if a target found an input that crashes or breaks its contract, saved in
# build-fuzz/findings/<target>/ (fix it, then add the input to tests/fuzz/regression/<target>/,
# which the normal test suite replays). See docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build_all=false
if [[ ${1:-} == --build-all ]]; then
  build_all=true
  shift
fi
seconds=${1:-60}
[[ $# -le 1 && $seconds =~ ^[0-9]+$ ]] || { echo "usage: scripts/fuzz.sh [--build-all] [SECONDS]" >&2; exit 2; }
dir=build-fuzz
targets=(scenario urdf result)
declare -A max_len=([scenario]=16384 [urdf]=32768 [result]=1024)

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is needed (scripts/install-deps.sh)" >&2; exit 2; }
# -O1 and line tables: fast enough to fuzz and to run the suite, stacks with file:line (-O2 makes
# the instrumented build several times slower to compile); libstdc++'s bounds checks on. A unity
# build, as scripts/build.sh.
mkdir -p "$dir"
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_FLAGS_FUZZ="-O1 -gline-tables-only -D_GLIBCXX_ASSERTIONS" -DCMAKE_C_FLAGS_FUZZ="-O1 -gline-tables-only" \
  -DDCGPLAN_FUZZ=ON -DDCGPLAN_BUILD_BENCHMARKS=OFF -DCMAKE_UNITY_BUILD=ON >"$dir/configure.log" 2>&1 ||
  { cat "$dir/configure.log" >&2; exit 1; }
if $build_all; then
  cmake --build "$dir" --parallel "$(nproc)"
else
  cmake --build "$dir" --parallel "$(nproc)" --target "${targets[@]/#/fuzz_}"
fi
[[ $seconds -gt 0 ]] || exit 0

robots=$(sed -n 's/^DCGPLAN_ROBOTS_DIR:PATH=//p' "$dir/CMakeCache.txt")
[[ -d $robots ]] && export ROS_PACKAGE_PATH=$robots

# Seeds, fresh every run (the corpus folders keep what the fuzzer found).
seeds=$dir/seeds
rm -rf "$seeds"
mkdir -p "$seeds"/{scenario,urdf,result} "$dir/dict"
for f in scenarios/*.yaml; do
  # The fuzz target reads scenarios as if they were in tests/data/scenarios.
  sed 's#urdf: robots/#urdf: ../../../scenarios/robots/#' "$f" >"$seeds/scenario/$(basename "$f")"
done
cp tests/data/scenarios/*.yaml tests/data/generality/*.yaml tests/data/invalid/*.yaml "$seeds/scenario/"
cp scenarios/robots/*.urdf tests/data/invalid/broken.urdf "$seeds/urdf/"
[[ -d $robots ]] && find "$robots" -name '*.urdf' -exec cp {} "$seeds/urdf/" \;
cp tests/fuzz/corpus/result/* "$seeds/result/"
for t in "${targets[@]}"; do
  [[ -d tests/fuzz/regression/$t ]] && cp tests/fuzz/regression/"$t"/* "$seeds/$t/" 2>/dev/null || true
done
# Dictionaries: the scenario schema's keys, URDF's elements and attributes.
grep -oE '"[a-z_]+"[[:space:]]*:' schemas/scenario.schema.json | sed -E 's/"([a-z_]+)".*/"\1:"/' | sort -u >"$dir/dict/scenario.dict"
printf '"%s"\n' '- ' '[' ']' '{' '}' '&a ' '*a' '<<: ' '!!str ' '0.0' '-1e308' '1e-320' >>"$dir/dict/scenario.dict"
for w in robot link joint origin xyz rpy axis limit lower upper velocity effort mimic multiplier offset \
  collision visual geometry box size cylinder radius length sphere mesh filename scale parent child \
  type revolute continuous prismatic fixed floating planar inertial name package:// file://; do
  printf '"%s"\n' "$w"
done >"$dir/dict/urdf.dict"

# Leaks inside third-party libraries that are known and explained (tests/sanitizers/lsan.supp).
export LSAN_OPTIONS="suppressions=$src/tests/sanitizers/lsan.supp"
status=0
summary=()
for t in "${targets[@]}"; do
  corpus=$dir/corpus/$t findings=$dir/findings/$t
  rm -rf "$findings"
  mkdir -p "$corpus" "$findings"
  dict=()
  [[ -f $dir/dict/$t.dict ]] && dict=(-dict="$dir/dict/$t.dict")
  log=$dir/fuzz-$t.log
  echo "fuzz.sh: $t for $seconds s (log: $log)"
  rc=0
  # -timeout: an input taking longer than 10 s counts as a hang; -rss_limit_mb: as a memory blow-up.
  "$dir/tests/fuzz/fuzz_$t" "$corpus" "$seeds/$t" "${dict[@]}" -max_total_time="$seconds" \
    -max_len="${max_len[$t]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -seed="${DCGPLAN_FUZZ_SEED:-0}" \
    -artifact_prefix="$findings/" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  line="$t: ${runs:-?} executions (${speed:-?}/s) in $seconds s, coverage ${cov:-?} edges, corpus $(find "$corpus" -type f | wc -l) inputs"
  if [[ $rc -ne 0 ]] || [[ -n $(ls -A "$findings") ]]; then
    line+=", FINDING (exit $rc): $(ls "$findings" | tr '\n' ' ')"
    grep -m1 -B2 -A25 -E '^==[0-9]+==ERROR|runtime error|fuzz finding|deadly signal' "$log" >&2 || tail -40 "$log" >&2
    status=1
  fi
  summary+=("$line")
done
printf 'fuzz.sh: %s\n' "${summary[@]}"
[[ $status -eq 0 ]] || echo "fuzz.sh: findings in $src/$dir/findings/ (reproduce: $dir/tests/fuzz/fuzz_TARGET FILE)" >&2
exit "$status"
