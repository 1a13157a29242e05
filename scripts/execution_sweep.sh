#!/usr/bin/env bash
# execution_sweep.sh: the measurement of docs/execution.md. Plans benchmarks 1-5 (default planner,
# one thread, so the plans are the same on every run) and executes every plan in perturbed worlds
# in the three modes (closed loop, closed loop with replanning, open loop), through
# scripts/bench.sh --execute; then writes one CSV row per plan and mode, and the table per benchmark.
#
#   scripts/execution_sweep.sh [--seeds FIRST-LAST] [--trials N] [--out DIR] [-- RUN_FLAGS...]
#
# RUN_FLAGS go to every `dcgplan run` (e.g. -- --goal-margin 0 to plan without the goal margin).
#
# Perturbations: cube_position=0.02 cube_yaw=0.17 start_q=0.05, and belt_speed=0.2 on benchmark 5.
# Each execution runs its trials on one thread (two executions at a time); its "seconds" is the
# wall time of its trials. Output: DIR/executions.csv and the Markdown table on stdout.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=1-5
trials=100
out=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --) shift; break ;;
    -h | --help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "execution_sweep.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
out=${out:-results/$(date +%Y-%m-%d)-execution-s$seeds}
mkdir -p "$out"
perturb="--perturb cube_position=0.02 --perturb cube_yaw=0.17 --perturb start_q=0.05"
declare -A modes=([closed]="" [replan]="--replan" [open]="--mode open-loop")
for mode in closed replan open; do
  for group in static belt; do
    if [[ $group == static ]]; then
      scenarios="scenarios/benchmark1.yaml scenarios/benchmark2.yaml scenarios/benchmark3.yaml scenarios/benchmark4.yaml"
      extra=""
    else
      scenarios="scenarios/benchmark5.yaml"
      extra="--perturb belt_speed=0.2"
    fi
    run=$out/$mode-$group
    [[ -d $run ]] && rm -rf "$run"
    scripts/bench.sh --scenarios "$scenarios" --seeds "$seeds" --threads 1 --jobs 2 --out "$run" \
      --execute "--trials $trials --threads 1 $perturb $extra ${modes[$mode]}" -- "$@" >/dev/null
  done
done
/usr/bin/python3 - "$out" <<'PY'
import csv, glob, json, os, statistics, sys

out = sys.argv[1]
rows = []
for path in sorted(glob.glob(os.path.join(out, "*", "*.execute.json"))):
    job = os.path.basename(path)[: -len(".execute.json")]
    scenario, _, seed = job.rsplit("-", 2)
    e = json.load(open(path))
    rows.append({
        "scenario": scenario, "seed": int(seed[1:]),
        "mode": e["mode"] + (" + replan" if e["replan"] else ""), "perturb": e["perturb"],
        "trials": e["trials"], "succeeded": e["succeeded"], "success_rate": e["success_rate"],
        "redraws": e["redraws"], "replans": e["replans"], "trials_replanned": e["trials_replanned"],
        "failures": ";".join(f"{c}:{n}" for c, n in sorted(e["failures"].items())),
        "execution_median_s": e["execution_time_s"]["median"], "execution_max_s": e["execution_time_s"]["max"],
        "seconds": e["seconds"],
    })
with open(os.path.join(out, "executions.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)

order = ["closed-loop", "closed-loop + replan", "open-loop"]
print("| benchmark | mode | plans | trials | success | per plan (lowest) | failures | replans | seconds per 100 trials (max) |")
print("|---|---|---:|---:|---:|---:|---|---:|---:|")
for scenario in sorted({r["scenario"] for r in rows}):
    for mode in order:
        g = [r for r in rows if r["scenario"] == scenario and r["mode"] == mode]
        if not g:
            continue
        trials = sum(r["trials"] for r in g)
        ok = sum(r["succeeded"] for r in g)
        failures = {}
        for r in g:
            for item in filter(None, r["failures"].split(";")):
                cause, n = item.split(":")
                failures[cause] = failures.get(cause, 0) + int(n)
        text = ", ".join(f"{c} {n}" for c, n in sorted(failures.items(), key=lambda x: -x[1])) or "none"
        lowest = min(r["success_rate"] for r in g)
        per100 = max(r["seconds"] * 100 / r["trials"] for r in g)
        print(f"| {scenario} | {mode} | {len(g)} | {trials} | {100 * ok / trials:.1f} % | {100 * lowest:.0f} % | {text} | "
              f"{sum(r['replans'] for r in g)} | {per100:.2f} |")
PY
