#!/usr/bin/env bash
# generality.sh: the generality suite (tests/data/generality/*.yaml: other arms, bases, boxes and
# tasks) over seeds with scripts/bench.sh, every result checked by both verifiers (`dcgplan verify`
# and `dcgplan verify --independent`), and a Markdown table per scenario: solved / verified out of
# the runs, median planning and execution time. See docs/performance.md ("Generality").
set -euo pipefail

readonly PROG=generality.sh
SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
readonly REPO_DIR=${SCRIPT_DIR%/scripts}

usage() {
  cat <<'EOF'
Usage: scripts/generality.sh [--robots DIR] [--seeds FIRST-LAST] [--out DIR] [--resume] [-- BENCH_ARGS...]

Runs every scenario of tests/data/generality/ with 2 threads, one job at a time, for the seeds
(default 1-5) and the scenarios' time limit (60 s), then verifies every result with both
verifiers (a result counts as verified when both accept it) and prints the table of
docs/performance.md. The run folder (default results/<YYYY-MM-DD>-generality) holds bench.sh's
files plus verify.csv (job, the exit codes of verify and of verify --independent) and
generality.md (the table).

  --robots DIR   Folder that holds example-robot-data (the Franka Panda), put on ROS_PACKAGE_PATH
                 (default: ../shared/robots next to the repository, if it exists)
  --seeds RANGE  Seeds, inclusive range (default 1-5)
  --out DIR      Run folder
  --resume       Go on with an existing run folder (bench.sh --resume)
  -- ARGS        Passed on to scripts/bench.sh (e.g. -- --time-limit 30)
EOF
}

robots=""
[[ -d $REPO_DIR/../shared/robots ]] && robots=$(cd "$REPO_DIR/../shared/robots" && pwd)
seeds=1-5
out=results/$(date +%F)-generality
resume=()
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --robots) robots=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --resume) resume=(--resume); shift ;;
    -h | --help) usage; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "$PROG: error: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[[ -n $robots && -d $robots/example-robot-data ]] ||
  { echo "$PROG: error: no folder with example-robot-data (the Panda): give --robots DIR" >&2; exit 2; }
export ROS_PACKAGE_PATH=$robots${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}

scenarios=("$REPO_DIR"/tests/data/generality/*.yaml)
"$SCRIPT_DIR/bench.sh" --scenarios "${scenarios[*]}" --seeds "$seeds" --threads 2 --jobs 1 --label generality \
  --out "$out" "${resume[@]}" "${extra[@]}"

# The same binary as bench.sh's.
dcgplan=${DCGPLAN:-$(command -v dcgplan || echo "$REPO_DIR/build/app/dcgplan")}
echo "job,verify_exit_code,independent_exit_code" > "$out/verify.csv"
for result in "$out"/*.h5; do
  job=$(basename "$result" .h5)
  code=0 independent=0
  "$dcgplan" verify "$result" > "$out/$job.verify.txt" 2>&1 || code=$?
  "$dcgplan" verify --independent "$result" > "$out/$job.independent.txt" 2>&1 || independent=$?
  echo "$job,$code,$independent" >> "$out/verify.csv"
done

/usr/bin/python3 - "$out" <<'EOF' | tee "$out/generality.md"
import csv, statistics, sys
folder = sys.argv[1]
verified = {row["job"]: row["verify_exit_code"] == "0" and row["independent_exit_code"] == "0"
            for row in csv.DictReader(open(f"{folder}/verify.csv"))}
runs = {}
for row in csv.DictReader(open(f"{folder}/summary.csv")):
    runs.setdefault(row["scenario"], []).append(row)
print("| scenario | solved | solved and verified | median planning [s] | median execution [s] |")
print("|---|--:|--:|--:|--:|")
total = solved_all = verified_all = 0
for scenario in sorted(runs):
    rows = runs[scenario]
    solved = [r for r in rows if r["status"] == "solved"]
    ok = [r for r in solved if verified.get(r["job"], False)]
    total += len(rows); solved_all += len(solved); verified_all += len(ok)
    plan = f"{statistics.median(float(r['planning_time_s']) for r in solved):.2f}" if solved else "-"
    execution = f"{statistics.median(float(r['execution_time_s']) for r in solved):.1f}" if solved else "-"
    print(f"| {scenario} | {len(solved)}/{len(rows)} | {len(ok)}/{len(solved)} | {plan} | {execution} |")
print(f"| **all** | **{solved_all}/{total}** ({100 * solved_all / max(total, 1):.0f} %) | **{verified_all}/{solved_all}** | | |")
EOF
