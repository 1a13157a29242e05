#!/usr/bin/env bash
# bench.sh: benchmark sweeps of dcgplan (scenarios x planners x strategies x threads x seeds), one
# `dcgplan run` per job, run with GNU parallel on this machine or as a Slurm job array, and
# collected into <run folder>/summary.csv with `dcgplan info --csv`. See docs/benchmarking.md.
set -euo pipefail

readonly PROG=bench.sh
SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
readonly SCRIPT_DIR
readonly REPO_DIR=${SCRIPT_DIR%/scripts}
ORIGINAL_ARGS=("$@")

usage() {
  cat <<'EOF'
Usage: scripts/bench.sh [OPTIONS] [-- DCGPLAN_RUN_FLAGS...]
       scripts/bench.sh --collect RUN_FOLDER

Runs a benchmark sweep: every scenario x planner x strategy x thread count x seed is one job, one
`dcgplan run`. Jobs run in parallel with GNU parallel (or, with --slurm, as a Slurm job array).
Each job writes JOB.h5 (the result), JOB.log (dcgplan's stderr) and JOB.rc (its exit code) into
the run folder; afterwards the `dcgplan info --csv` rows of all results are collected into
RUN_FOLDER/summary.csv. Analyse it with scripts/report.py RUN_FOLDER.

Sweep axes:
  --scenarios "FILE..."   Scenario files, space-separated
                          (default: scenarios/benchmark1.yaml ... benchmark5.yaml of the repository)
  --seeds FIRST-LAST      Seeds, inclusive range, or a single seed N (default: 1-10)
  --planners "P..."       Planners, each passed as `--planner P` (dcg, ompl-rrt, ompl-kpiece,
                          ompl-sst, ompl-est, ompl-pdst; default: none, i.e. dcg). Job names then
                          include the planner.
  --strategies "S..."     Node-selection strategies, each passed as `--strategy S`
                          (informed, uniform; default: none, i.e. dcgplan's default). Job names
                          then include the strategy.
  --threads "N..."        Worker threads per job; several values make another axis (default: 1)

Execution:
  --jobs N                Jobs run at the same time (default: cores / threads, at least 1)
  --time-limit S          Passed to every job as --time-limit S (default: the scenario's, else 60)
  --label NAME            Run folder name suffix (default: sweep)
  --out DIR               Run folder (default: results/<YYYY-MM-DD>-<label> in the current folder)
  --resume                Use an existing run folder: skip jobs that already have a result
                          (JOB.h5 whose exit code was 0 or 1); jobs interrupted or failed before
                          are run again. Without --resume an existing run folder is refused.
  --slurm                 Do not run anything here: write RUN_FOLDER/slurm.sh, a Slurm job-array
                          script with one array task per pending job (same commands), and print
                          how to submit it. Collect afterwards with --collect RUN_FOLDER.
  --submit                With --slurm: also submit it with sbatch, plus a collect job that runs
                          after the array has finished (sbatch --dependency=afterany).
  --sbatch-args "ARGS"    Extra options for sbatch with --submit (e.g. "--partition=short")
  --collect RUN_FOLDER    Only (re)collect RUN_FOLDER/summary.csv from the results present
  --execute "ARGS"        After each job that solved, also `dcgplan execute JOB.h5 ARGS --json` into
                          JOB.execute.json (e.g. --execute "--trials 100 --perturb cube_position=0.02");
                          scripts/report.py adds the success rates per scenario (docs/execution.md)
  --simulate              After each job that solved, also `dcgplan simulate JOB.h5 --json` into
                          JOB.simulate.json (the plan in MuJoCo, docs/simulate.md); summary.csv gets
                          the columns sim_goal_reached, sim_max_torque_ratio, sim_max_tracking_error_m,
                          sim_contacts (empty for jobs without a simulation) and scripts/report.py a
                          table of them per scenario. With --resume, solved jobs without a
                          JOB.simulate.json are simulated (not planned again).
  --no-speed              Do not measure the machine's speed before and after the jobs (bench_control, about
                          8 s; the rows' steps_per_s_before and steps_per_s_after stay empty)
  --dry-run               Write the run folder and job list, print the commands, run nothing
  -h, --help              This help
  -- FLAGS...             Everything after -- is passed to every `dcgplan run`
                          (e.g. -- --targets uniform --optimize 5)

dcgplan: $DCGPLAN if set, else `dcgplan` on PATH, else the build's (build/app/dcgplan).

Files in the run folder: jobs.tsv (job name, scenario, seed, threads, strategy, planner), jobs.txt (the
command of every job), run-job.sh (the job wrapper), sweep.txt (how the sweep was started),
parallel-joblog.tsv, slurm.sh (with --slurm), machine-speed.csv (bench_control's control steps
per second before and after the jobs: the machine's speed and load; $BENCH_CONTROL, else the build's
next to dcgplan; not with --slurm), summary.csv (dcgplan info --csv columns, with the run's commit,
preset and non-default settings, plus strategy, job, exit_code, planner, steps_per_s_before,
steps_per_s_after), execute-args and JOB.execute.json (with --execute),
simulate and JOB.simulate.json (with --simulate).

Exit status: 0 every job ran and has a result (whether it found a solution within the time limit
or not: both are data), 1 some job failed (no result: see its JOB.log), 2 bad usage or a scenario
that does not validate, 130 interrupted (results so far are still collected; finish with --resume).
EOF
}

die_usage() {
  echo "$PROG: error: $*" >&2
  echo "Try '$PROG --help'." >&2
  exit 2
}

# die MESSAGE [EXIT_CODE]: the message alone on stderr, then exit (1 unless given).
die() {
  echo "$PROG: error: $1" >&2
  exit "${2:-1}"
}

is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }

# A file-name-safe version of a string (job names and CSV fields).
sanitize() { printf '%s' "$1" | tr -c 'A-Za-z0-9._+-' '_'; }

find_dcgplan() {
  if [[ -n ${DCGPLAN:-} ]]; then
    [[ -x $DCGPLAN ]] || die "DCGPLAN=$DCGPLAN is not an executable" 2
    DCGPLAN_BIN=$(realpath "$DCGPLAN")
  elif command -v dcgplan >/dev/null 2>&1; then
    DCGPLAN_BIN=$(realpath "$(command -v dcgplan)")
  elif [[ -x $REPO_DIR/build/app/dcgplan ]]; then
    DCGPLAN_BIN=$REPO_DIR/build/app/dcgplan
  else
    die "no dcgplan: not on PATH and not built ($REPO_DIR/build/app/dcgplan); build it with scripts/build.sh or set DCGPLAN" 2
  fi
}

# The machine's speed: control steps per second of bench_control's hand-over step (benchmark 1,
# torque limits on; the median of 3 repetitions of 1 s), so that two sweeps on two machines, or
# under two loads, compare by their ratio. $BENCH_CONTROL if set, else the build's next to dcgplan.
find_bench_control() {
  BENCH_CONTROL_BIN=${BENCH_CONTROL:-$(dirname "$DCGPLAN_BIN")/../tests/benchmarks/bench_control}
  [[ -x $BENCH_CONTROL_BIN ]] || BENCH_CONTROL_BIN=""
}

# measure_speed RUN_FOLDER WHEN: appends "WHEN,UTC time,steps per second" to machine-speed.csv.
measure_speed() {
  [[ -n $BENCH_CONTROL_BIN ]] || return 0
  local speed
  speed=$("$BENCH_CONTROL_BIN" --benchmark_filter='^BM_HandOver_Benchmark1/1$' --benchmark_min_time=1 \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null |
    /usr/bin/python3 -c 'import json, sys
rows = [b for b in json.load(sys.stdin)["benchmarks"] if b.get("aggregate_name") == "median"]
print("%.0f" % rows[0]["items_per_second"])') || { echo "$PROG: warning: $BENCH_CONTROL_BIN failed; no machine speed" >&2; return 0; }
  [[ -f $1/machine-speed.csv ]] || echo "when,utc,control_steps_per_s" >"$1/machine-speed.csv"
  echo "$2,$(date -u +%Y-%m-%dT%H:%M:%SZ),$speed" >>"$1/machine-speed.csv"
  echo "$PROG: machine speed $2 the jobs: $speed control steps/s (bench_control)"
}

# The machine-speed columns of every row: the first measurement before and the last after the
# jobs (empty without bench_control).
speed_columns() {
  if [[ -s $1/machine-speed.csv ]]; then
    awk -F, '$1 == "before" && b == "" { b = $3 } $1 == "after" { a = $3 } END { printf "%s,%s", b, a }' "$1/machine-speed.csv"
  else
    printf ','
  fi
}

# The physics columns of a job from its JOB.simulate.json (four empty fields without one).
simulate_columns() {
  if [[ -s $1 ]]; then
    /usr/bin/python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
print("%d,%.6g,%.6g,%d" % (d["goal_reached"], d["max_torque_ratio"], d["max_tracking_error_m"], len(d["contacts"]) + d.get("contacts_left_off", 0)))' "$1"
  else
    echo ",,,"
  fi
}

# ---------------------------------------------------------------------------------------------
# collect RUN_FOLDER: summary.csv from the results of the jobs in jobs.tsv.
# Sets COLLECT_MISSING to the number of jobs without a result.
collect() {
  local run=$1 quiet=${2:-0}
  [[ -f $run/jobs.tsv ]] || die "$run is not a run folder (no jobs.tsv)" 2
  local tmp=$run/.summary.rows.tmp header="" n_rows=0 line out name _scen _seed _threads strategy planner rc speed
  COLLECT_MISSING=0
  speed=$(speed_columns "$run")
  : >"$tmp"
  while IFS=$'\t' read -r name _scen _seed _threads strategy planner; do
    [[ $name == job ]] && continue  # the header
    if [[ ! -f $run/$name.h5 ]]; then
      if [[ $quiet -eq 0 ]]; then
        echo "$PROG: warning: job $name has no result ($run/$name.h5); see $run/$name.log" >&2
      fi
      COLLECT_MISSING=$((COLLECT_MISSING + 1))
      continue
    fi
    rc=$(cat "$run/$name.rc" 2>/dev/null || echo "")
    # Read from inside the run folder: the `file` column is then the result's name, not a path of
    # this machine.
    if ! out=$(cd "$run" && "$DCGPLAN_BIN" info --csv "$name.h5" 2>.info.err); then
      echo "$PROG: warning: 'dcgplan info --csv $run/$name.h5' failed: $(cat "$run/.info.err")" >&2
      COLLECT_MISSING=$((COLLECT_MISSING + 1))
      continue
    fi
    local first=1
    while IFS= read -r line; do
      line=${line%$'\r'}
      [[ -z $line ]] && continue
      if [[ $first == 1 && $line == scenario,* ]]; then
        if [[ -z $header ]]; then
          header=$line
        elif [[ $line != "$header" ]]; then
          die "dcgplan info --csv: the header of $name.h5 differs from the others' (mixed versions?)"
        fi
        first=0
        continue
      fi
      first=0
      if [[ -f $run/simulate ]]; then
        printf '%s,%s,%s,%s,%s,%s,%s\n' "$line" "$strategy" "$name" "$rc" "${planner:-dcg}" "$speed" "$(simulate_columns "$run/$name.simulate.json")" >>"$tmp"
      else
        printf '%s,%s,%s,%s,%s,%s\n' "$line" "$strategy" "$name" "$rc" "${planner:-dcg}" "$speed" >>"$tmp"
      fi
      n_rows=$((n_rows + 1))
    done <<<"$out"
  done <"$run/jobs.tsv"
  rm -f "$run/.info.err"
  if [[ -z $header ]]; then
    # No result at all: the header documented for `dcgplan info --csv`.
    header="scenario,seed,threads,status,planning_time_s,execution_time_s,first_solution_time_s,iterations,tree_nodes,controllers_simulated,control_steps,qp_solves,qp_time_s,distance_queries,plan_controllers,dcgplan_version,file,first_execution_time_s,route_bound_s,max_torque_ratio,dcgplan_commit,preset,settings"
  fi
  local extra=""
  [[ -f $run/simulate ]] && extra=",sim_goal_reached,sim_max_torque_ratio,sim_max_tracking_error_m,sim_contacts"
  { printf '%s,strategy,job,exit_code,planner,steps_per_s_before,steps_per_s_after%s\n' "$header" "$extra"; cat "$tmp"; } >"$run/summary.csv.tmp"
  mv "$run/summary.csv.tmp" "$run/summary.csv"
  rm -f "$tmp"
  echo "$PROG: $n_rows results collected into $run/summary.csv" \
    "($COLLECT_MISSING without a result)"
}

# ---------------------------------------------------------------------------------------------
scenarios=()
seeds=1-10
strategies=()
planners=()
threads_list=(1)
jobs=""
time_limit=""
label=sweep
out=""
resume=0
slurm=0
submit=0
sbatch_args=""
collect_dir=""
dry_run=0
execute_args=""
simulate=0
measure_speed_of_machine=1
passthrough=()

need_value() { [[ $# -ge 2 ]] || die_usage "$1 needs a value"; }

while [[ $# -gt 0 ]]; do
  opt=$1
  # --opt=value
  if [[ $opt == --*=* ]]; then
    set -- "${opt%%=*}" "${opt#*=}" "${@:2}"
    opt=$1
  fi
  case $opt in
    -h | --help) usage; exit 0 ;;
    --scenarios) need_value "$@"; read -r -a scenarios <<<"$2"; shift 2 ;;
    --seeds) need_value "$@"; seeds=$2; shift 2 ;;
    --strategies) need_value "$@"; read -r -a strategies <<<"$2"; shift 2 ;;
    --planners) need_value "$@"; read -r -a planners <<<"$2"; shift 2 ;;
    --threads) need_value "$@"; read -r -a threads_list <<<"$2"; shift 2 ;;
    --jobs) need_value "$@"; jobs=$2; shift 2 ;;
    --time-limit) need_value "$@"; time_limit=$2; shift 2 ;;
    --label) need_value "$@"; label=$2; shift 2 ;;
    --out) need_value "$@"; out=$2; shift 2 ;;
    --resume) resume=1; shift ;;
    --slurm) slurm=1; shift ;;
    --submit) submit=1; shift ;;
    --sbatch-args) need_value "$@"; sbatch_args=$2; shift 2 ;;
    --collect) need_value "$@"; collect_dir=$2; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --execute) need_value "$@"; execute_args=$2; shift 2 ;;
    --simulate) simulate=1; shift ;;
    --no-speed) measure_speed_of_machine=0; shift ;;
    --) shift; passthrough=("$@"); break ;;
    *) die_usage "unknown option '$opt'" ;;
  esac
done

find_dcgplan

if [[ -n $collect_dir ]]; then
  [[ -d $collect_dir ]] || die "no run folder $collect_dir" 2
  collect "$(realpath "$collect_dir")"
  [[ $COLLECT_MISSING -eq 0 ]] || exit 1
  exit 0
fi

# ---- check the options
if [[ ${#scenarios[@]} -eq 0 ]]; then
  scenarios=("$REPO_DIR"/scenarios/benchmark{1,2,3,4,5}.yaml)
fi
if [[ $seeds =~ ^([0-9]+)-([0-9]+)$ ]]; then
  seed_first=${BASH_REMATCH[1]}
  seed_last=${BASH_REMATCH[2]}
elif is_uint "$seeds"; then
  seed_first=$seeds
  seed_last=$seeds
else
  die_usage "--seeds wants FIRST-LAST or N, not '$seeds'"
fi
# Base 10 even with leading zeros.
seed_first=$((10#$seed_first))
seed_last=$((10#$seed_last))
[[ $seed_first -le $seed_last ]] || die_usage "--seeds $seeds: FIRST is larger than LAST"
[[ ${#threads_list[@]} -gt 0 ]] || die_usage "--threads needs at least one value"
max_threads=0
for t in "${threads_list[@]}"; do
  if ! is_uint "$t" || [[ $t -lt 1 ]]; then die_usage "--threads wants positive integers, not '$t'"; fi
  if [[ $t -gt $max_threads ]]; then max_threads=$t; fi
done
for s in "${strategies[@]}"; do
  [[ $s == informed || $s == uniform ]] || die_usage "--strategies: unknown strategy '$s' (informed, uniform)"
done
known_planners=" dcg ompl-rrt ompl-kpiece ompl-sst ompl-est ompl-pdst "
for p in "${planners[@]}"; do
  [[ $known_planners == *" $p "* ]] || die_usage "--planners: unknown planner '$p' (${known_planners# })"
done
if [[ -n $time_limit ]]; then
  [[ $time_limit =~ ^[0-9]*\.?[0-9]+$ ]] || die_usage "--time-limit wants seconds, not '$time_limit'"
fi
if [[ -z $jobs ]]; then
  jobs=$(($(nproc) / max_threads))
  [[ $jobs -ge 1 ]] || jobs=1
fi
if ! is_uint "$jobs" || [[ $jobs -lt 1 ]]; then die_usage "--jobs wants a positive integer, not '$jobs'"; fi
[[ $submit -eq 0 || $slurm -eq 1 ]] || die_usage "--submit needs --slurm"
[[ -n $label && $label != */* ]] || die_usage "--label wants a name without '/'"
if [[ ${#strategies[@]} -gt 0 ]]; then
  for f in "${passthrough[@]}"; do
    if [[ $f == --strategy || $f == --strategy=* ]]; then
      die_usage "--strategies and '-- --strategy' together: use one of them"
    fi
  done
fi
for f in "${passthrough[@]}"; do
  case $f in
    -o | --output | --output=* | --seed | --seed=* | --threads | --threads=*)
      die_usage "'-- $f': the sweep sets $f itself (see --seeds, --threads)" ;;
    --planner | --planner=*)
      [[ ${#planners[@]} -eq 0 ]] || die_usage "--planners and '-- --planner' together: use one of them" ;;
  esac
done

scenario_paths=()
for s in "${scenarios[@]}"; do
  [[ -f $s ]] || die "no scenario file '$s'" 2
  scenario_paths+=("$(realpath "$s")")
done
# Refuse bad scenarios before starting dozens of jobs that would all fail.
if ! "$DCGPLAN_BIN" validate "${scenario_paths[@]}" >/dev/null; then
  die "a scenario does not validate (see above): nothing was run" 2
fi

# The strategy column of summary.csv: the --strategies value, else a --strategy among the
# passed-through flags, else "default".
default_strategy=default
for ((i = 0; i < ${#passthrough[@]}; i++)); do
  case ${passthrough[i]} in
    --strategy) default_strategy=${passthrough[i + 1]:-default} ;;
    --strategy=*) default_strategy=${passthrough[i]#--strategy=} ;;
  esac
done

# ---- the run folder
if [[ -z $out ]]; then
  out=results/$(date +%Y-%m-%d)-$label
fi
if [[ -e $out ]]; then
  if [[ $resume -eq 0 ]]; then
    die "run folder $out already exists: use --resume to complete it (jobs with a result are skipped), or choose another with --out or --label" 2
  fi
  [[ -d $out ]] || die "$out exists and is not a folder" 2
fi
mkdir -p "$out"
run=$(realpath "$out")

# The job wrapper: stderr into JOB.log, the exit code into JOB.rc; "no solution" is data.
cat >"$run/run-job.sh" <<'EOF'
#!/usr/bin/env bash
# run-job.sh JOB COMMAND...: one job of a dcgplan sweep (written by scripts/bench.sh).
# Runs COMMAND with its stderr in JOB.log and its exit code in JOB.rc next to this script.
# Exits 0 when dcgplan ran (exit 0: solved, 1: no solution within the time limit), else with
# dcgplan's exit code.
set -uo pipefail
dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
job=$1
shift
previous_rc=$(cat "$dir/$job.rc" 2>/dev/null || echo "")
rm -f "$dir/$job.rc"
# What an earlier run of this job, killed while writing its result, left: a temporary of dcgplan's
# atomic write (never a result under the final name).
rm -f "$dir/.$job.h5.tmp-"*
start=$SECONDS
if [[ $previous_rc == 0 && -f $dir/$job.h5 ]]; then
  rc=0  # solved before (--resume): only what follows the plan is missing, e.g. its simulation
else
  "$@" 2>"$dir/$job.log"
  rc=$?
fi
# With bench.sh --execute: the plan executed in perturbed worlds (the arguments in execute-args).
if [[ $rc -eq 0 && -s $dir/execute-args ]]; then
  read -r -a execute_args <"$dir/execute-args"
  if ! "$1" execute "$dir/$job.h5" "${execute_args[@]}" --json >"$dir/$job.execute.json.tmp" 2>>"$dir/$job.log"; then
    rc=3  # the execution failed to run: see JOB.log
  else
    mv "$dir/$job.execute.json.tmp" "$dir/$job.execute.json"
  fi
fi
# With bench.sh --simulate: the plan replayed in MuJoCo (exit 0: physics agrees, 1: it does not;
# both are data; 2 and above: it did not run).
if [[ $rc -eq 0 && -f $dir/simulate ]]; then
  "$1" simulate "$dir/$job.h5" --json >"$dir/$job.simulate.json.tmp" 2>>"$dir/$job.log"
  sim_rc=$?
  if [[ $sim_rc -le 1 ]]; then
    mv "$dir/$job.simulate.json.tmp" "$dir/$job.simulate.json"
  else
    rm -f "$dir/$job.simulate.json.tmp"
    rc=4  # the simulation failed to run: see JOB.log
  fi
fi
echo "$rc" >"$dir/$job.rc"
case $rc in
  0) what="solved" ;;
  1) what="no solution" ;;
  129 | 130 | 143) what="interrupted" ;;  # SIGHUP, SIGINT, SIGTERM: the result says "interrupted"
  *) what="FAILED (see $dir/$job.log)" ;;
esac
echo "$job: $what, exit $rc, $((SECONDS - start)) s"
case $rc in
  0 | 1) exit 0 ;;
  *) exit "$rc" ;;
esac
EOF
chmod +x "$run/run-job.sh"

{
  printf '# %s\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  printf '%q ' "$0" "${ORIGINAL_ARGS[@]}"
  printf '\n# dcgplan: %s (%s)\n' "$DCGPLAN_BIN" "$("$DCGPLAN_BIN" --version 2>/dev/null || echo unknown)"
} >>"$run/sweep.txt" 2>/dev/null || true

if [[ -n $execute_args ]]; then printf '%s\n' "$execute_args" >"$run/execute-args"; else rm -f "$run/execute-args"; fi
if [[ $simulate -eq 1 ]]; then echo 1 >"$run/simulate"; else rm -f "$run/simulate"; fi

# ---- the jobs
job_names=()
declare -A seen_names=()
pending=()
printf 'job\tscenario\tseed\tthreads\tstrategy\tplanner\n' >"$run/jobs.tsv.tmp"
: >"$run/jobs.txt.tmp"
strategy_axis=("${strategies[@]}")
[[ ${#strategy_axis[@]} -gt 0 ]] || strategy_axis=("")
planner_axis=("${planners[@]}")
[[ ${#planner_axis[@]} -gt 0 ]] || planner_axis=("")
# The planner column of summary.csv: the --planners value, else a --planner among the
# passed-through flags, else dcg.
default_planner=dcg
for ((i = 0; i < ${#passthrough[@]}; i++)); do
  case ${passthrough[i]} in
    --planner) default_planner=${passthrough[i + 1]:-dcg} ;;
    --planner=*) default_planner=${passthrough[i]#--planner=} ;;
  esac
done
for scen in "${scenario_paths[@]}"; do
  base=$(sanitize "$(basename "${scen%.*}")")
  for planner in "${planner_axis[@]}"; do
    for strategy in "${strategy_axis[@]}"; do
      for t in "${threads_list[@]}"; do
        for ((seed = seed_first; seed <= seed_last; seed++)); do
          name=$base${planner:+-$planner}${strategy:+-$strategy}-t$t-s$seed
          cmd=("$run/run-job.sh" "$name" "$DCGPLAN_BIN" run "$scen" -o "$run/$name.h5"
            --seed "$seed" --threads "$t")
          if [[ -n $time_limit ]]; then cmd+=(--time-limit "$time_limit"); fi
          if [[ -n $strategy ]]; then cmd+=(--strategy "$strategy"); fi
          if [[ -n $planner ]]; then cmd+=(--planner "$planner"); fi
          cmd+=("${passthrough[@]}")
          line=$(printf '%q ' "${cmd[@]}")
          line=${line% }
          [[ -z ${seen_names[$name]:-} ]] ||
            die_usage "two jobs named $name (scenario files with the same name?)"
          seen_names[$name]=1
          job_names+=("$name")
          printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$scen" "$seed" "$t" \
            "$(sanitize "${strategy:-$default_strategy}")" "$(sanitize "${planner:-$default_planner}")" >>"$run/jobs.tsv.tmp"
          printf '%s\n' "$line" >>"$run/jobs.txt.tmp"
          # Done: a result whose exit code says it ran to the end (0 or 1).
          rc=$(cat "$run/$name.rc" 2>/dev/null || echo "")
          if [[ -f $run/$name.h5 && ( -z $rc || $rc == 0 || $rc == 1 ) ]] &&
            [[ $simulate -eq 0 || $rc != 0 || -f $run/$name.simulate.json ]]; then
            continue
          fi
          pending+=("$line")
        done
      done
    done
  done
done
mv "$run/jobs.tsv.tmp" "$run/jobs.tsv"
mv "$run/jobs.txt.tmp" "$run/jobs.txt"
n_total=${#job_names[@]}
n_pending=${#pending[@]}
echo "$PROG: run folder $run: $n_total jobs, $((n_total - n_pending)) already have a result, $n_pending to run"

# ---- Slurm
if [[ $slurm -eq 1 ]]; then
  if [[ -n $time_limit ]]; then
    # Twice the planning limit plus five minutes for loading, writing and the optimisation phase.
    minutes=$(awk -v s="$time_limit" 'BEGIN { m = int((2 * s + 59) / 60) + 5; print m }')
  else
    minutes=30
  fi
  if [[ $n_pending -eq 0 ]]; then
    echo "$PROG: nothing to run: every job has a result; collecting"
    collect "$run"
    exit 0
  fi
  # shellcheck disable=SC2016 # $SLURM_ARRAY_TASK_ID is expanded by the job script
  {
    echo '#!/usr/bin/env bash'
    echo "#SBATCH --job-name=dcgplan-$(sanitize "$label")"
    echo "#SBATCH --array=1-$n_pending"
    echo "#SBATCH --ntasks=1"
    echo "#SBATCH --cpus-per-task=$max_threads"
    echo "#SBATCH --time=$minutes"
    echo "#SBATCH --output=\"$run/slurm-%A_%a.out\""
    echo "# A dcgplan sweep as a Slurm job array, written by scripts/bench.sh: array task i runs"
    echo "# the i-th job that had no result yet. After all tasks: scripts/bench.sh --collect $run"
    echo 'set -euo pipefail'
    echo 'case "${SLURM_ARRAY_TASK_ID:?submit this script with sbatch}" in'
    for ((i = 0; i < n_pending; i++)); do
      echo "  $((i + 1))) exec ${pending[i]} ;;"
    done
    echo '  *) echo "slurm.sh: no job for array task $SLURM_ARRAY_TASK_ID" >&2; exit 2 ;;'
    echo 'esac'
  } >"$run/slurm.sh"
  chmod +x "$run/slurm.sh"
  echo "$PROG: wrote $run/slurm.sh ($n_pending array tasks)"
  if [[ $submit -eq 1 ]]; then
    command -v sbatch >/dev/null 2>&1 || die "--submit: sbatch is not on PATH" 2
    read -r -a extra <<<"$sbatch_args"
    array_id=$(sbatch --parsable "${extra[@]}" "$run/slurm.sh")
    array_id=${array_id%%;*}
    echo "$PROG: submitted job array $array_id"
    collect_id=$(sbatch --parsable "${extra[@]}" --dependency="afterany:$array_id" \
      --job-name="dcgplan-$(sanitize "$label")-collect" --output="$run/slurm-collect-%j.out" \
      --wrap="DCGPLAN=$(printf '%q' "$DCGPLAN_BIN") $(printf '%q' "$SCRIPT_DIR/bench.sh") --collect $(printf '%q' "$run")")
    echo "$PROG: submitted collect job ${collect_id%%;*} (runs after the array): $run/summary.csv"
  else
    echo "$PROG: submit it with: sbatch $run/slurm.sh"
    echo "$PROG: then, when all tasks are done: $SCRIPT_DIR/bench.sh --collect $run"
  fi
  exit 0
fi

if [[ $dry_run -eq 1 ]]; then
  printf '%s\n' "${pending[@]}"
  exit 0
fi

# ---- run here with GNU parallel
# Ctrl-C reaches this script and parallel; parallel passes SIGINT on to the running jobs (each in
# its own process group), which then write their result with status "interrupted" and exit 130;
# --resume runs them again.
command -v parallel >/dev/null 2>&1 || die "GNU parallel is not installed (Debian package 'parallel')" 2
interrupted=0
trap 'interrupted=1' INT TERM
parallel_rc=0
if [[ $n_pending -gt 0 ]]; then
  BENCH_CONTROL_BIN=""
  if [[ $measure_speed_of_machine -eq 1 ]]; then
    find_bench_control
    [[ -n $BENCH_CONTROL_BIN ]] || echo "$PROG: warning: no bench_control (build the benchmarks or set BENCH_CONTROL): summary.csv gets no machine speed" >&2
  fi
  measure_speed "$run" before
  echo "$PROG: running $n_pending jobs, $jobs at a time, with ${DCGPLAN_BIN}"
  printf '%s\n' "${pending[@]}" |
    PARALLEL_SHELL=/bin/bash parallel --will-cite --jobs "$jobs" --joblog "+$run/parallel-joblog.tsv" \
      --termseq INT,15000,TERM,2000,KILL,25 ||
    parallel_rc=$?
  [[ $interrupted -eq 1 ]] || measure_speed "$run" after
fi
trap - INT TERM
collect "$run" "$interrupted"
if [[ $interrupted -eq 1 ]]; then
  echo "$PROG: interrupted; finish the sweep with --resume --out $run" >&2
  exit 130
fi
if [[ $parallel_rc -ne 0 || $COLLECT_MISSING -gt 0 ]]; then
  echo "$PROG: some jobs failed (see their .log files in $run)" >&2
  exit 1
fi
exit 0
