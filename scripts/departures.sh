#!/usr/bin/env bash
# departures.sh: what each departure of `--paper` from the paper's algorithm, and each of ours that
# the preset turns off, does to the search: `--paper` alone, then `--paper` with one switch set the
# other way, one bench.sh sweep per variant, side by side on the same seeds. The rows, with a
# `variant` column, go to OUT/departures.csv (docs/performance.md's table "departures";
# docs/planner.md lists the departures). Branch and bound (--prune) is left out: without
# --optimize it never prunes anything.
set -euo pipefail

readonly PROG=departures.sh
SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
readonly SCRIPT_DIR

usage() {
  cat <<'EOF'
Usage: scripts/departures.sh [--seeds FIRST-LAST] [--time-limit S] [--out DIR] [--only "VARIANT..."]

Runs benchmarks 1-5 with `--paper` and with `--paper` plus one switch, 2 threads, one run at a
time, and writes OUT/departures.csv (bench.sh's summary.csv rows of every variant, with a first
column `variant`). Each variant's run folder is OUT/VARIANT; an interrupted sweep goes on where it
stopped when started again with the same --out.

  --seeds RANGE     Seeds (default 1001-1005)
  --time-limit S    Per run (default 300; a run without a solution counts as S in the table)
  --out DIR         Folder (default results/<YYYY-MM-DD>-departures)
  --only "V..."     Only these variants (default: all, listed by --list)
  --list            The variants and their flags
EOF
}

# variant name and the flags it adds to --paper
variants=(
  "paper:"
  "informed-selection:--strategy informed"
  "informed-targets:--targets informed"
  "first-expansion-transitions:--no-repeat-transitions"
  "min-random-duration:--min-random-duration 0.1"
  "timed-random-motion:--controller random_motion=timed"
  "clamped-pd:--controller random_max_error=0.25"
  "handover-reach-check:--controller handover_reach_check=true"
  "goal-margin:--goal-margin 0.02"
  "shortcuts:--shortcut"
  "torque-limits:--torque-limits"
  "no-fail-fast:--controller fail_fast=false"
  "all-pair-barriers:--controller skip_kept_apart_pairs=false"
)

seeds=1001-1005
time_limit=300
out=results/$(date +%F)-departures
only=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --only) only=" $2 "; shift 2 ;;
    --list) for v in "${variants[@]}"; do printf '%-28s --paper %s\n' "${v%%:*}" "${v#*:}"; done; exit 0 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "$PROG: error: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
mkdir -p "$out"

merged=$out/departures.csv.tmp
: >"$merged"
for v in "${variants[@]}"; do
  name=${v%%:*}
  [[ -z $only || $only == *" $name "* ]] || continue
  read -r -a flags <<<"${v#*:}"
  resume=()
  [[ -d $out/$name ]] && resume=(--resume)
  "$SCRIPT_DIR/bench.sh" --seeds "$seeds" --threads 2 --jobs 1 --time-limit "$time_limit" --out "$out/$name" \
    "${resume[@]}" -- --paper "${flags[@]}"
  if [[ ! -s $merged ]]; then
    head -1 "$out/$name/summary.csv" | sed 's/^/variant,/' >"$merged"
  fi
  tail -n +2 "$out/$name/summary.csv" | sed "s/^/$name,/" >>"$merged"
done
mv "$merged" "$out/departures.csv"
echo "$PROG: $(($(wc -l <"$out/departures.csv") - 1)) rows -> $out/departures.csv"
