#!/usr/bin/env bash
# A real sweep: 2 scenarios x 2 seeds, 3 s time limit, 1 thread per job, 2 jobs in parallel.
# Every job leaves result, log and exit code; summary.csv has a row per job that agrees with the
# result files; report.py's table agrees with statistics computed from summary.csv; the plots are
# valid PNGs; --resume runs nothing when everything has a result, and only the missing and the
# interrupted jobs when the sweep grows; Ctrl-C leaves an "interrupted" result, exit 130, and
# --resume completes it; a job that fails (bad flags) makes the sweep exit 1.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
need_parallel
need_python
need_info_csv
B1=$SRC/scenarios/benchmark1.yaml
B2=$SRC/scenarios/benchmark2.yaml
run=$WORK/sweep
jobs=(benchmark1-t1-s1 benchmark1-t1-s2 benchmark2-t1-s1 benchmark2-t1-s2)

expect_rc 0 "$BENCH" --scenarios "$B1 $B2" --seeds 1-2 --threads 1 --jobs 2 --time-limit 3 --out "$run"
grep -q "4 jobs, 0 already have a result, 4 to run" "$WORK/last.out" || fail "job count"
if [[ -x $BENCH_CONTROL ]]; then
  [[ $(grep -c '^before,\|^after,' "$run/machine-speed.csv") -eq 2 ]] || fail "machine-speed.csv: not one speed before and one after"
else
  grep -q "no bench_control" "$WORK/last.out" "$WORK/last.err" 2>/dev/null || fail "no warning about the missing bench_control"
fi
[[ $(grep -cE ': (solved|no solution), exit [01], ' "$WORK/last.out") -eq 4 ]] || fail "4 job lines"
for j in "${jobs[@]}"; do
  [[ -f $run/$j.h5 ]] || fail "$j: no result"
  grep -q "benchmark" "$run/$j.log" || fail "$j: dcgplan's stderr is not in $j.log"
  [[ $(cat "$run/$j.rc") =~ ^[01]$ ]] || fail "$j: exit code $(cat "$run/$j.rc")"
done
[[ $(grep -c run-job.sh "$run/parallel-joblog.tsv") -eq 4 ]] || fail "joblog has not 4 jobs"

# summary.csv: the documented columns plus strategy, job, exit_code; a row per job, agreeing with
# the result files.
cat >"$WORK/check_summary.py" <<'PY'
import csv, math, os, re, sys
import h5py
run, jobs = sys.argv[1], sys.argv[2:]
head = ("scenario,seed,threads,status,planning_time_s,execution_time_s,first_solution_time_s,"
        "iterations,tree_nodes,controllers_simulated,control_steps,qp_solves,qp_time_s,"
        "distance_queries,plan_controllers,dcgplan_version,file,first_execution_time_s,route_bound_s,"
        "max_torque_ratio,dcgplan_commit,preset,settings,strategy,job,exit_code,planner,"
        "steps_per_s_before,steps_per_s_after").split(",")
with open(f"{run}/summary.csv", newline="") as f:
    reader = csv.DictReader(f)
    assert reader.fieldnames == head, f"header {reader.fieldnames}"
    rows = list(reader)
assert [r["job"] for r in rows] == jobs, [r["job"] for r in rows]
for r in rows:
    j = r["job"]
    assert r["scenario"] == j.split("-")[0] and r["seed"] == j.rsplit("-s", 1)[1], j
    assert r["threads"] == "1" and r["strategy"] == "default" and r["planner"] == "dcg", r
    assert r["status"] in ("solved", "time_limit", "failed"), r["status"]
    assert (r["status"] == "solved") == (r["exit_code"] == "0"), r
    assert open(f"{run}/{j}.rc").read().strip() == r["exit_code"]
    assert r["preset"] == "default" and re.fullmatch(r"time_limit=[0-9.]+", r["settings"]), r  # the sweep's --time-limit
    assert r["dcgplan_commit"] != "", r
    if os.path.exists(os.environ["BENCH_CONTROL"]):  # bench_control ran before and after the jobs
        assert float(r["steps_per_s_before"]) > 1000 and float(r["steps_per_s_after"]) > 1000, r
    else:
        assert r["steps_per_s_before"] == r["steps_per_s_after"] == "", r
    with h5py.File(f"{run}/{j}.h5") as h:
        a = h["result"].attrs
        assert a["status"] == r["status"], j
        for k in ("planning_time_s", "execution_time_s", "tree_nodes", "iterations"):
            want, got = float(a[k]), float(r[k]) if r[k] not in ("", "nan", "NaN") else math.nan
            assert (math.isnan(want) and math.isnan(got)) or abs(want - got) <= 1e-6 * max(1, abs(want)), (j, k, want, got)
    if r["status"] == "solved":  # a plan is never faster than its route's bound
        assert 0 < float(r["route_bound_s"]) <= float(r["execution_time_s"]), r
        assert 0 < float(r["max_torque_ratio"]) <= 1.0, r  # torque limits on: our arm has inertials
print(f"check_summary: {len(rows)} rows agree with the result files")
PY
check "summary.csv against the results" "$PY" "$WORK/check_summary.py" "$run" "${jobs[@]}"

# The report: table against the CSV, plots.
expect_rc 0 "$PY" "$REPORT" "$run"
cp "$WORK/last.out" "$WORK/report.txt"
check "table against summary.csv" "$PY" "$HERE/check_report.py" "$run/summary.csv" "$WORK/report.txt"
pngs=("$run/planning_time.png" "$run/tree_growth.png")
# No run searched on after its first plan: no anytime curve, and the report says so.
[[ ! -e $run/anytime.png ]] || fail "an anytime.png for a sweep without --optimize"
grep -q "no anytime.png" "$WORK/last.err" || fail "report.py does not say why there is no anytime.png"
# Short runs still draw their tree's growth: a progress row every 50 ms for the first 2 s.
check "progress of a short run" "$PY" - "$run" <<'PY'
import glob, sys, h5py, numpy as np
for path in glob.glob(sys.argv[1] + "/*.h5"):
    with h5py.File(path, "r") as f:
        t = np.asarray(f["/progress/t_wall"])
    # Once a second would give none before 1 s; every 50 ms gives several while the search runs
    # (worker 0 samples between its controllers; shortening the plan samples nothing).
    assert len(t[t < 0.25]) >= 2, (path, t)
print("progress: dense in the first seconds")
PY
if grep -q ',solved,' "$run/summary.csv"; then
  example=$(grep -l '^0$' "$run"/*.rc | head -1)
  example=$(basename "$example" .rc)
  pngs+=("$run/$example-joints.png" "$run/$example-cube_height.png" "$run/$example-modes.png")
else
  echo "note: no job solved within 3 s: the per-result plots are tested by report_synthetic"
fi
check "valid PNGs" "$PY" "$HERE/check_png.py" "${pngs[@]}"

# --resume with everything done: nothing runs, nothing changes.
touch "$WORK/marker"
sleep 1
expect_rc 0 "$BENCH" --scenarios "$B1 $B2" --seeds 1-2 --threads 1 --jobs 2 --time-limit 3 --out "$run" --resume
grep -q "4 jobs, 4 already have a result, 0 to run" "$WORK/last.out" || fail "resume count"
[[ -z $(find "$run" -name '*.h5' -newer "$WORK/marker") ]] || fail "--resume ran jobs again"
[[ $(grep -c run-job.sh "$run/parallel-joblog.tsv") -eq 4 ]] || fail "--resume started jobs"

# Without --resume the folder is refused.
expect_rc 2 "$BENCH" --scenarios "$B1 $B2" --seeds 1-2 --threads 1 --time-limit 3 --out "$run"
grep -q "already exists: use --resume" "$WORK/last.err" || fail "no clear refusal"
# The message is the message: the exit code is not printed into it.
! grep -Eq " 2$" "$WORK/last.err" || fail "bench.sh printed its exit code into the message: $(cat "$WORK/last.err")"

# Grow the sweep to seeds 1-3, one job marked interrupted: exactly those 3 jobs run.
echo 130 >"$run/benchmark1-t1-s1.rc"
expect_rc 0 "$BENCH" --scenarios "$B1 $B2" --seeds 1-3 --threads 1 --jobs 2 --time-limit 2 --out "$run" --resume --no-speed
grep -q "6 jobs, 3 already have a result, 3 to run" "$WORK/last.out" || fail "grown resume count"
ran=$(find "$run" -name '*.h5' -newer "$WORK/marker" -printf '%f\n' | sort | tr '\n' ' ')
[[ $ran == "benchmark1-t1-s1.h5 benchmark1-t1-s3.h5 benchmark2-t1-s3.h5 " ]] || fail "resume ran: $ran"
check "grown summary.csv" "$PY" "$WORK/check_summary.py" "$run" \
  benchmark1-t1-s1 benchmark1-t1-s2 benchmark1-t1-s3 benchmark2-t1-s1 benchmark2-t1-s2 benchmark2-t1-s3
# --slurm on a complete sweep: nothing to submit, no array script.
expect_rc 0 "$BENCH" --scenarios "$B1 $B2" --seeds 1-3 --threads 1 --time-limit 2 --out "$run" --resume --slurm
grep -q "nothing to run" "$WORK/last.out" || fail "--slurm on a complete sweep"
[[ ! -e $run/slurm.sh ]] || fail "an empty job array was written"
expect_rc 0 "$PY" "$REPORT" --no-plots "$run"
cp "$WORK/last.out" "$WORK/report2.txt"
check "grown table against summary.csv" "$PY" "$HERE/check_report.py" "$run/summary.csv" "$WORK/report2.txt"

# Ctrl-C (SIGINT to the sweep's process group, as a terminal sends it): the running job writes
# its result with status "interrupted" and exit code 130, no further job starts, the sweep exits
# 130 after collecting, the report leaves the run out, and --resume runs it again.
int=$WORK/interrupted
set -m  # the sweep in its own process group, with SIGINT not ignored
# (--optimize: the job keeps searching even after a first solution, so it is surely still running.)
"$BENCH" --scenarios "$B1" --seeds 1-2 --threads 1 --jobs 1 --time-limit 60 --out "$int" \
  -- --optimize 60 >"$WORK/int.out" 2>&1 &
pid=$!
set +m
for _ in $(seq 150); do
  [[ -s $int/benchmark1-t1-s1.log ]] && break  # dcgplan has started
  sleep 0.1
done
sleep 1
kill -INT -- "-$pid"
rc=0
wait "$pid" || rc=$?
[[ $rc -eq 130 ]] || { cat "$WORK/int.out" >&2; fail "interrupted sweep: exit $rc, expected 130"; }
[[ $(cat "$int/benchmark1-t1-s1.rc") -eq 130 ]] || fail "interrupted job: exit code not 130"
[[ ! -e $int/benchmark1-t1-s2.log ]] || fail "a job started after the interrupt"
grep -q "finish the sweep with --resume" "$WORK/int.out" || fail "no hint to resume"
grep -qE ",interrupted,.*,benchmark1-t1-s1,130,dcg,[0-9]*,$" "$int/summary.csv" || fail "interrupted row (no speed after an interrupted sweep)"
expect_rc 0 "$PY" "$REPORT" --no-plots "$int"
grep -q "1 runs (1 interrupted left out" "$WORK/last.out" || fail "report counts the interrupted run"
expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1-2 --threads 1 --jobs 2 --time-limit 1 --out "$int" --resume
grep -q "2 jobs, 0 already have a result, 2 to run" "$WORK/last.out" || fail "resume after interrupt"
! grep -q ",interrupted," "$int/summary.csv" || fail "still interrupted after --resume"

# The planners axis: a job per planner, named after it; the planner column of summary.csv and the
# result files' planner attribute say which planned; the report's table has a planner column.
pl=$WORK/planners
expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1 --planners "dcg ompl-est" --jobs 2 --time-limit 5 --out "$pl" --no-speed
[[ ! -e $pl/machine-speed.csv ]] || fail "--no-speed: the machine's speed was measured"
for j in benchmark1-dcg-t1-s1 benchmark1-ompl-est-t1-s1; do
  [[ -f $pl/$j.h5 ]] || fail "$j: no result"
  want=${j#benchmark1-}
  want=${want%-t1-s1}
  grep -q ",$j,[01],$want," "$pl/summary.csv" || fail "$j: no summary row with planner $want"
  [[ $("$PY" -c "import h5py,sys; print(h5py.File(sys.argv[1]).attrs['planner'])" "$pl/$j.h5") == "$want" ]] ||
    fail "$j: the result file's planner attribute is not $want"
done
grep -q -- "--planner ompl-est" "$pl/jobs.txt" || fail "jobs.txt: no --planner in the command"
expect_rc 0 "$PY" "$REPORT" --no-plots "$pl"
grep -q "| benchmark | planner |" "$WORK/last.out" || fail "report: no planner column"
cp "$WORK/last.out" "$WORK/report3.txt"
check "planners table against summary.csv" "$PY" "$HERE/check_report.py" "$pl/summary.csv" "$WORK/report3.txt"
expect_rc 2 "$BENCH" --scenarios "$B1" --seeds 1 --planners "ompl-prm" --out "$WORK/unknown-planner"
grep -q "unknown planner 'ompl-prm'" "$WORK/last.err" || fail "unknown planner not refused clearly"

# --execute: every solved plan executed in perturbed worlds; the report's success rates are the
# JSON files' counts.
ex=$WORK/execute
expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1-2 --jobs 2 --out "$ex" --no-speed --execute "--trials 5 --perturb cube_position=0.02 --threads 1"
for j in benchmark1-t1-s1 benchmark1-t1-s2; do
  [[ -f $ex/$j.execute.json ]] || fail "$j: no execute.json"
done
expect_rc 0 "$PY" "$REPORT" --no-plots "$ex"
succeeded=$("$PY" -c "import json,sys; print(sum(json.load(open(f))['succeeded'] for f in sys.argv[1:]))" "$ex"/*.execute.json)
rate=$("$PY" -c "print(f'{100.0 * $succeeded / 10:.1f} %')")
grep -q "| benchmark1 | dcg | default | closed-loop | cube_position=0.02 | 2 | 10 | $rate |" "$WORK/last.out" ||
  fail "report: no execution row with 10 trials and $rate"
expect_rc 1 "$BENCH" --scenarios "$B1" --seeds 1 --out "$WORK/bad-execute" --execute "--perturb cube_size=1"
grep -q "unknown perturbation" "$WORK/bad-execute/benchmark1-t1-s1.log" || fail "the failed execution's reason is not in the log"

# --simulate: every solved plan in MuJoCo; summary.csv's physics columns are the JSON files' values,
# and a --resume of a folder planned without it simulates the solved jobs without planning them again.
sim=$WORK/simulate
expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1-2 --jobs 2 --out "$sim"
[[ ! -e $sim/benchmark1-t1-s1.simulate.json ]] || fail "a sweep without --simulate simulated"
head -1 "$sim/summary.csv" | grep -q sim_goal_reached && fail "physics columns without --simulate"
planned=$(sha256sum "$sim/benchmark1-t1-s1.h5")
expect_rc 0 "$BENCH" --scenarios "$B1" --seeds 1-2 --jobs 2 --out "$sim" --resume --simulate
[[ $(sha256sum "$sim/benchmark1-t1-s1.h5") == "$planned" ]] || fail "--resume --simulate planned a solved job again"
head -1 "$sim/summary.csv" | grep -q ",sim_goal_reached,sim_max_torque_ratio,sim_max_tracking_error_m,sim_contacts$" ||
  fail "summary.csv: no physics columns"
for j in benchmark1-t1-s1 benchmark1-t1-s2; do
  [[ -f $sim/$j.simulate.json ]] || fail "$j: no simulate.json"
  want=$("$PY" -c "import json,sys; d=json.load(open(sys.argv[1])); print('%d,%.6g,%.6g,%d' % (d['goal_reached'], d['max_torque_ratio'], d['max_tracking_error_m'], len(d['contacts'])))" "$sim/$j.simulate.json")
  grep -qE ",$j,0,dcg,[0-9]+,[0-9]+,$want\$" "$sim/summary.csv" || fail "$j: summary.csv's machine speed or physics columns are not $want"
done
expect_rc 0 "$PY" "$REPORT" --no-plots "$sim"
grep -q "| benchmark1 | dcg | default | 2 |" "$WORK/last.out" || fail "report: no simulation row of 2 plans"

# A job that fails (dcgplan refuses its flags) is a failure of the sweep: exit 1, its log kept.
expect_rc 1 "$BENCH" --scenarios "$B1" --seeds 1 --threads 1 --out "$WORK/bad" -- --optimize -1
grep -q "FAILED" "$WORK/last.out" || fail "the failed job is not reported"
[[ $(cat "$WORK/bad/benchmark1-t1-s1.rc") -eq 2 ]] || fail "exit code 2 not recorded"
[[ -s $WORK/bad/benchmark1-t1-s1.log ]] || fail "the failed job's log is empty"
grep -q "benchmark1-t1-s1 has no result" "$WORK/last.err" || fail "missing result not reported"
[[ $(wc -l <"$WORK/bad/summary.csv") -eq 1 ]] || fail "summary.csv of a failed sweep"
echo "PASS"
