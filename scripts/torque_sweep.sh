#!/usr/bin/env bash
# torque_sweep.sh: the same scenarios and seeds planned with and without torque limits, the two
# runs of each seed one after the other (so that the machine's load falls on both alike), every
# result checked with `dcgplan verify` and `dcgplan verify --independent`. Writes
# OUT/{on,off}/NAME-sSEED.h5 and OUT/torques.csv (the `dcgplan info --csv` row of each run plus
# torque_limits, verify_rc and independent_rc), then prints the
# table of docs/dynamics.md (scripts/torque_report.py). See docs/dynamics.md.
set -euo pipefail

usage() {
  cat <<'USAGE'
Usage: scripts/torque_sweep.sh [--seeds FIRST-LAST] [--threads N] [--time-limit S] --out DIR SCENARIO.yaml...

  --seeds RANGE     Seeds, inclusive (default 1-10)
  --threads N       Planner threads per run (default 2)
  --time-limit S    Per run (default: the scenario's, else 60)
  --out DIR         Output folder (created; an existing one is resumed: runs with a result are kept)
Environment: DCGPLAN (the binary; default build/app/dcgplan), ROS_PACKAGE_PATH (for the Panda).
USAGE
}

repo=$(cd "$(dirname "$0")/.." && pwd)
dcgplan=${DCGPLAN:-$repo/build/app/dcgplan}
seeds=1-10 threads=2 out="" limit=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --time-limit) limit=(--time-limit "$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "torque_sweep.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) break ;;
  esac
done
[[ -n $out && $# -gt 0 ]] || { usage >&2; exit 2; }
first=${seeds%-*} last=${seeds#*-}
mkdir -p "$out/on" "$out/off"
csv=$out/torques.csv
for scenario in "$@"; do
  name=$(basename "$scenario" .yaml)
  for ((seed = first; seed <= last; seed++)); do
    for setting in on off; do
      result=$out/$setting/$name-s$seed.h5
      [[ -f $result ]] && continue
      flag=--torque-limits
      [[ $setting == off ]] && flag=--no-torque-limits
      "$dcgplan" run "$scenario" -o "$result" --seed "$seed" --threads "$threads" "${limit[@]}" "$flag" \
        >/dev/null 2>"$out/$setting/$name-s$seed.log" || true
    done
  done
done
header=""
: >"$csv.tmp"
for setting in on off; do
  for result in "$out/$setting"/*.h5; do
    rc=0 independent_rc=0
    "$dcgplan" verify "$result" >/dev/null 2>&1 || rc=$?
    "$dcgplan" verify --independent "$result" >/dev/null 2>&1 || independent_rc=$?
    rows=$("$dcgplan" info --csv "$result")
    [[ -z $header ]] && header="$(head -1 <<<"$rows"),torque_limits,verify_rc,independent_rc" && echo "$header" >"$csv.tmp"
    echo "$(tail -1 <<<"$rows"),$setting,$rc,$independent_rc" >>"$csv.tmp"
  done
done
mv "$csv.tmp" "$csv"
/usr/bin/python3 "$repo/scripts/torque_report.py" "$csv"
