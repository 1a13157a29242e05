#!/usr/bin/env bash
# report.py and plot_result.py on hand-made data: a summary.csv with several strategies, groups
# without a solved run or with a single one, NaN written as "nan" and as "", benchmark10 after
# benchmark2; the table is checked against statistics computed from the CSV by check_report.py
# (and one row by hand); the plots are complete PNGs. No planning.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
need_python

run=$WORK/run
mkdir -p "$run"
check "make_result solved" "$PY" "$HERE/make_result.py" "$run/benchmark1-informed-t1-s1.h5"
check "make_result unsolved" "$PY" "$HERE/make_result.py" --unsolved "$run/benchmark1-informed-t1-s4.h5"
H=scenario,seed,threads,status,planning_time_s,execution_time_s,first_solution_time_s,iterations,tree_nodes,controllers_simulated,control_steps,qp_solves,qp_time_s,distance_queries,plan_controllers,dcgplan_version,file,strategy,job,exit_code
row() { # scenario seed status planning execution strategy [file]
  echo "$1,$2,1,$3,$4,$5,$4,10,20,30,40,40,0.1,50,3,test,${7:-$run/none-$1-$6-$2.h5},$6,$1-$6-t1-s$2,0"
}
{
  echo "$H"
  row benchmark1 1 solved 1.0 10.0 informed "$run/benchmark1-informed-t1-s1.h5"
  row benchmark1 2 solved 2.0 12.0 informed
  row benchmark1 3 solved 4.5 15.0 informed
  row benchmark1 4 time_limit 30.0 nan informed "$run/benchmark1-informed-t1-s4.h5"
  row benchmark1 1 solved 5.25 20.0 uniform
  row benchmark1 2 time_limit 30.0 "" uniform
  row benchmark10 1 solved 7.125 33.3 informed
  row benchmark10 2 solved 9.0 31.1 informed
  row benchmark2 1 time_limit 30.0 nan informed
  row benchmark2 2 time_limit 30.0 nan informed
  row benchmark2 1 solved 12.5 40.0 uniform
  row benchmark2 2 solved 13.75 44.5 uniform
  row benchmark2 3 interrupted 3.0 nan uniform
} >"$run/summary.csv"

expect_rc 0 "$PY" "$REPORT" "$run" --ompl-log "$WORK/ompl"
cp "$WORK/last.out" "$WORK/report.txt"
# OMPL's benchmark log format, one log per scenario, read back by a reader written from its grammar.
check "OMPL benchmark logs" "$PY" "$HERE/check_ompl_log.py" "$run/summary.csv" "$WORK/ompl/benchmark1.log" \
  "$WORK/ompl/benchmark2.log" "$WORK/ompl/benchmark10.log"
check "table against the CSV" "$PY" "$HERE/check_report.py" "$run/summary.csv" "$WORK/report.txt"
# By hand: planning 1, 2, 4.5 -> mean 2.5, SEM sqrt(3.25 / 3) = 1.04, median 2; execution 10, 12,
# 15 -> 12.33 [1.45], 12; 3 of 4 solved.
grep -qF "| benchmark1 | informed | 2.50 [1.04] | 2.00 | 12.33 [1.45] | 12.00 | 75 % (3/4) | 4 |" \
  "$WORK/report.txt" || fail "benchmark1/informed row"
grep -qF "| benchmark1 | uniform | 5.25 [–] | 5.25 | 20.00 [–] | 20.00 | 50 % (1/2) | 2 |" \
  "$WORK/report.txt" || fail "benchmark1/uniform row (one solved run: no SEM)"
grep -qF "| benchmark2 | informed | – | – | – | – | 0 % (0/2) | 2 |" "$WORK/report.txt" ||
  fail "benchmark2/informed row (no solved run)"
grep -qF "| benchmark2 | uniform | 13.12 [0.62] | 13.12 | 42.25 [2.25] | 42.25 | 100 % (2/2) | 2 |" \
  "$WORK/report.txt" || fail "benchmark2/uniform row (the interrupted run left out)"
[[ $(grep -c '^| benchmark[0-9]' "$WORK/report.txt") -eq 5 ]] || fail "not 5 table rows"
grep -qF "13 runs (1 interrupted left out" "$WORK/report.txt" || fail "note on interrupted runs"
grep -q "1 thread per run" "$WORK/report.txt" || fail "note on threads"
grep -q "route bound" "$WORK/report.txt" && fail "a bound table for a summary without route_bound_s"
[[ -f $run/report.md ]] && grep -qF "$(sed -n 3p "$WORK/report.txt")" "$run/report.md" ||
  fail "report.md lacks the table"
plots=(planning_time tree_growth anytime benchmark1-informed-t1-s1-joints benchmark1-informed-t1-s1-cube_height
  benchmark1-informed-t1-s1-modes)
for p in "${plots[@]}"; do
  grep -qF "($p.png)" "$run/report.md" || fail "report.md does not link $p.png"
done
pngs=()
for p in "${plots[@]}"; do pngs+=("$run/$p.png"); done
check "valid PNGs" "$PY" "$HERE/check_png.py" "${pngs[@]}"
# The anytime curve's median by hand: three runs' progress, the best plan so far at each time,
# infinitely slow before a run's first plan.
cat >"$WORK/check_anytime.py" <<'PY'
import math, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import dcgplan_results as dr
nan = math.nan
runs = [{"t_wall": [1, 2, 3], "best_execution_time": [nan, 10, 8]},
        {"t_wall": [1, 2], "best_execution_time": [12, 12]},
        {"t_wall": [1], "best_execution_time": [nan]}]
got = dr.anytime_median(runs, np.array([0.5, 1.0, 2.5, 3.0]))
want = [math.inf, math.inf, 12.0, 12.0]
assert list(got) == want, (list(got), want)
two = dr.anytime_median(runs[:2], np.array([2.0, 3.0]))
assert list(two) == [11.0, 10.0], list(two)
print("check_anytime: medians as computed by hand")
PY
check "anytime medians" "$PY" "$WORK/check_anytime.py" "$SRC/scripts"
check "check_png rejects a truncated PNG" bash -c "head -c 500 '$run/planning_time.png' >'$WORK/cut.png'; ! '$PY' '$HERE/check_png.py' '$WORK/cut.png' 2>/dev/null"

# One strategy, the default: no strategy column.
mkdir "$WORK/plain"
grep -v uniform "$run/summary.csv" | sed 's/,informed,/,default,/' >"$WORK/plain/summary.csv"
expect_rc 0 "$PY" "$REPORT" --no-plots "$WORK/plain"
cp "$WORK/last.out" "$WORK/plain.txt"
check "plain table against the CSV" "$PY" "$HERE/check_report.py" "$WORK/plain/summary.csv" "$WORK/plain.txt"
grep -q '^| benchmark | planning time' "$WORK/plain.txt" || fail "strategy column without strategies"
[[ ! -e $WORK/plain/planning_time.png ]] || fail "--no-plots wrote plots"
expect_rc 0 "$PY" "$REPORT" --no-plots "$run"

# With the columns of dcgplan 0.2 (first plan, route bound): the bound table, medians by hand.
mkdir "$WORK/bounds"
{
  echo "$H,planner" | sed 's/,file,/,file,first_execution_time_s,route_bound_s,/'
  echo "benchmark1,1,1,solved,1,6.0,1,10,20,30,40,40,0.1,50,3,test,a.h5,9.0,3.0,default,j1,0,dcg"
  echo "benchmark1,2,1,solved,1,8.0,1,10,20,30,40,40,0.1,50,3,test,b.h5,10.0,2.0,default,j2,0,dcg"
  echo "benchmark1,3,1,solved,1,5.0,1,10,20,30,40,40,0.1,50,3,test,c.h5,5.0,nan,default,j3,0,dcg"
  echo "benchmark1,4,1,time_limit,30,nan,nan,10,20,30,40,40,0.1,50,0,test,d.h5,nan,nan,default,j4,1,dcg"
} >"$WORK/bounds/summary.csv"
expect_rc 0 "$PY" "$REPORT" --no-plots "$WORK/bounds"
cp "$WORK/last.out" "$WORK/bounds.txt"
check "table with bound columns against the CSV" "$PY" "$HERE/check_report.py" "$WORK/bounds/summary.csv" "$WORK/bounds.txt"
# First plans 9, 10, 5 -> 9; plans 6, 8, 5 -> 6; bounds 3, 2 (one nan) -> 2.5; ratios 2, 4 -> 3.
grep -qF "| benchmark1 | 9.00 | 6.00 | 2.50 | 3.00 | 3/4 |" "$WORK/bounds.txt" || fail "bound table row"
expect_rc 2 "$PY" "$REPORT" "$WORK/nothing-here"

# plot_result.py: the three plots of a solved result; nothing for a result without trajectory.
expect_rc 0 "$PY" "$PLOT" "$run/benchmark1-informed-t1-s1.h5" --out "$WORK/plots/new"
singles=("$WORK/plots/new/benchmark1-informed-t1-s1-"{joints,cube_height,modes}.png)
[[ $(cat "$WORK/last.out") == "$(printf '%s\n' "${singles[@]}")" ]] || fail "plot_result.py output list"
check "plot_result PNGs" "$PY" "$HERE/check_png.py" "${singles[@]}"
expect_rc 0 "$PY" "$PLOT" "$run/benchmark1-informed-t1-s1.h5"
[[ -f $run/benchmark1-informed-t1-s1-modes.png ]] || fail "plot_result.py default folder"
expect_rc 1 "$PY" "$PLOT" "$run/benchmark1-informed-t1-s4.h5" --out "$WORK/plots/unsolved"
grep -q "no trajectory" "$WORK/last.err" || fail "no message for a result without trajectory"
[[ -z $(ls "$WORK/plots/unsolved" 2>/dev/null) ]] || fail "plots of a result without trajectory"
expect_rc 2 "$PY" "$PLOT" "$WORK/missing.h5"
echo "PASS"
