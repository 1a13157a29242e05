#!/usr/bin/env bash
# cli_test.sh CHECK DCGPLAN SOURCE_DIR: one group of command-line checks; exits non-zero on the
# first failed expectation, saying which.
set -uo pipefail
check=$1 dcgplan=$2 src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
# expect CODE CMD...: runs CMD with stdout/stderr to out/err, checks its exit code.
expect() {
  local want=$1; shift
  "$@" >out 2>err
  local got=$?
  [ "$got" -eq "$want" ] || { cat out err >&2; fail "'$*' exited $got, expected $want"; }
}
contains() { grep -qF -- "$2" "$1" || { cat "$1" >&2; fail "$1 does not contain '$2'"; }; }
attr() { h5dump -a "$2" "$1" | grep -o '"[^"]*"' | tail -1 | tr -d '"'; }

case $check in
usage)
  expect 0 "$dcgplan" --help;          contains out "Subcommands:"
  expect 0 "$dcgplan" --version;       contains out "dcgplan 0."
  expect 2 "$dcgplan";                 contains err "subcommand"
  expect 2 "$dcgplan" frobnicate;      contains err "dcgplan: unknown command 'frobnicate'; the commands are run, validate"
  # A command of another name, and a typo of one: "did you mean".
  expect 2 "$dcgplan" plan "$src/scenarios/benchmark1.yaml"; contains err "unknown command 'plan' (did you mean 'run'?)"
  expect 2 "$dcgplan" verfy x.h5;      contains err "unknown command 'verfy' (did you mean 'verify'?)"
  expect 2 "$dcgplan" run;             contains err "scenario"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --no-such-option; contains err "dcgplan run: unknown option '--no-such-option'; see --help"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --time-limt 5
  contains err "dcgplan run: unknown option '--time-limt' (did you mean '--time-limit'?)"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" extra.yaml; contains err "dcgplan run: unexpected argument 'extra.yaml'"
  # Values: what was expected, in words (no range up to the largest double).
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --time-limit -5
  contains err "--time-limit: expected a number of seconds greater than 0, got '-5'"
  grep -q 179769 err && fail "the message names the largest double: $(cat err)"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --time-limit abc; contains err "got 'abc'"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads -3; contains err "--threads: expected a whole number of threads, at least 1"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads 0; contains err "at least 1, got '0'"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --seed -3; contains err "--seed: expected a whole number as seed, at least 0, got '-3'"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --optimize -1; contains err "--optimize: expected a number of seconds, 0 or more"
  expect 2 "$dcgplan" view x.h5 --frame-rate 0; contains err "--frame-rate: expected a number of poses per second from 1 to 1000, got '0'"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --strategy greedy
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --informed-targets goal,goal; contains err "--informed-targets"
  expect 2 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --planner no-such-planner; contains err "--planner"
  expect 0 "$dcgplan" run --help;      contains out "--time-limit"; contains out "--planner"
  # An on/off pair reads as its two names, without CLI11's "{false}" after the off one.
  contains out "--fail-fast,--no-fail-fast"
  grep -q '{false}' out && fail "--help shows {false}: $(grep -m1 '{false}' out)"
  [ -z "$(ls)" ] || [ "$(ls)" = "$(printf 'err\nout')" ] || fail "usage errors left files: $(ls)"
  ;;
validate)
  expect 0 "$dcgplan" validate "$src"/scenarios/benchmark*.yaml
  [ "$(grep -c ': valid' out)" -eq 5 ] || fail "expected 5 valid scenarios"
  expect 2 "$dcgplan" validate "$src/tests/data/invalid/several-errors.yaml"
  [ "$(wc -l <err)" -eq 3 ] || fail "expected the 3 errors of several-errors.yaml together"
  contains err "several-errors.yaml:3:1: colour: unknown key 'colour'"
  expect 2 "$dcgplan" validate "$src/scenarios/benchmark1.yaml" "$src/tests/data/invalid/empty-file.yaml"
  contains out "benchmark1.yaml: valid"
  contains err "empty-file.yaml:1:1: the file is empty"
  expect 2 "$dcgplan" validate "$work/does-not-exist.yaml"; contains err "cannot open the file"
  ;;
modes)
  expect 0 "$dcgplan" modes "$src/scenarios/benchmark1.yaml"
  contains out "benchmark1: 24 modes, 150 edges"
  [ "$(grep -cE '^[0-9]+ ' out)" -eq 24 ] || fail "expected 24 mode rows"
  expect 0 "$dcgplan" modes "$src/scenarios/benchmark1.yaml" --dot
  [ "$(grep -c ' -- ' out)" -eq 150 ] || fail "expected 150 DOT edges"
  contains out 'graph "benchmark1" {'
  ;;
run)
  expect 0 "$dcgplan" run "$src/tests/data/scenarios/one_arm.yaml" --threads 1 --seed 1
  [ -f one_arm.h5 ] || fail "the default output name is <scenario name>.h5"
  [ "$(attr one_arm.h5 /result/status)" = solved ] || fail "status is not solved"
  [ "$(attr one_arm.h5 /format)" = dcgplan-result ] || fail "format attribute missing"
  expect 0 "$dcgplan" verify one_arm.h5
  expect 0 "$dcgplan" verify --independent one_arm.h5; contains out "OK: no violations"
  # What a robot driver takes: per robot a trajectory_msgs/JointTrajectory (YAML) and a CSV, at
  # 250 Hz, on the planned motion and within the limits; the gripper's grasp and release.
  expect 0 "$dcgplan" export one_arm.h5 --joint-trajectory drive --rate 250
  /usr/bin/python3 - one_arm.h5 drive <<'PY' || fail "the exported joint trajectory"
import csv, sys, h5py, numpy as np, yaml
result, folder = sys.argv[1], sys.argv[2]
with h5py.File(result) as f:
    robot = f["/world/robots/A"]
    names = [n.decode() if isinstance(n, bytes) else n for n in robot.attrs["joint_names"]]
    lower, upper = robot.attrs["position_lower"], robot.attrs["position_upper"]
    vmax, amax = robot.attrs["velocity_limit"], robot.attrs["acceleration_limit"]
    end = f["/trajectory/t"][-1] - f["/trajectory/t"][0]
doc = yaml.safe_load(open(f"{folder}/A.yaml"))
assert doc["joint_names"] == names, (doc["joint_names"], names)
points = doc["points"]
t = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in points])
assert t[0] == 0 and abs(t[-1] - end) < 1e-6 and np.allclose(np.diff(t)[:-1], 1 / 250, atol=1e-9), t[:5]
q, qd, qdd = (np.array([p[k] for p in points]) for k in ("positions", "velocities", "accelerations"))
tol = lambda x: 1e-6 * np.maximum(np.abs(x), 1)
assert np.all(q >= lower - tol(lower) - 1e-4) and np.all(q <= upper + tol(upper) + 1e-4)
assert np.all(np.abs(qd) <= vmax + tol(vmax)) and np.all(np.abs(qdd) <= amax + tol(amax))
rows = list(csv.DictReader(open(f"{folder}/A.csv")))
assert len(rows) == len(points) and float(rows[-1]["q/" + names[0]]) == q[-1][0]
events = yaml.safe_load(open(f"{folder}/gripper_events.yaml"))["events"]
assert [(e["robot"], e["event"]) for e in events] == [("A", "grasp"), ("A", "release")], events
print(f"joint trajectory: {len(points)} points, within the limits; events {[e['event'] for e in events]}")
PY
  expect 0 "$dcgplan" info one_arm.h5 --csv
  [ "$(wc -l <out)" -eq 2 ] || fail "info --csv prints a header and one row"
  contains out "one_arm,1,1,solved,"
  # The route bound (last column): positive and no more than the plan's own execution time.
  awk -F, 'NR == 2 { exit !($19 > 0 && $19 <= $6) }' out || fail "route bound not in (0, execution time]: $(cat out)"
  # Same seed, one thread: the same trajectory.
  expect 0 "$dcgplan" run "$src/tests/data/scenarios/one_arm.yaml" --threads 1 --seed 1 -o again.h5
  cmp <(h5dump -d /trajectory/q one_arm.h5 | tail -n +3) <(h5dump -d /trajectory/q again.h5 | tail -n +3) >/dev/null ||
    fail "two runs with the same seed differ"
  # The paper's preset: its choices are logged, options given after it override them, the uniform
  # targets drawn and refused are counted in the file and shown by info (only when there are any).
  expect 1 "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --paper --time-limit 1 -o paper.h5
  contains err "strategy uniform, targets uniform, transitions at every expansion, every random motion kept"
  contains err "every random motion kept, no shortcuts, no branch and bound"
  expect 0 "$dcgplan" info paper.h5
  contains out "uniform random targets drawn"
  expect 1 "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --paper --strategy informed --no-repeat-transitions \
    --no-fail-fast --time-limit 1 -o paper.h5
  contains err "strategy informed, targets uniform, every random motion kept, no fail-fast"
  # Informed targets with a part off: logged, and the run plans with the others.
  expect 1 "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --informed-targets grasp,handover --time-limit 1 -o parts.h5
  contains err "targets informed (handover,grasp)"
  # Time limit without a solution: exit 1, file written, status time_limit.
  expect 1 "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --time-limit 1 -o limit.h5
  [ "$(attr limit.h5 /result/status)" = time_limit ] || fail "status is not time_limit"
  # ... with the reason in words: the crate's lid keeps every placement out of the goal region.
  contains err "why no plan: the cube reached"
  # (A grasps the cube within the first controllers; a sanitizer build may still be at the grasp.)
  grep -Eq "the cube was never put down inside the goal region. The last step, A placing the cube on table|never succeeded is A grasping the cube from table" err ||
    fail "the diagnosis names neither the placement nor the grasp: $(grep 'why no plan' err)"
  expect 0 "$dcgplan" info limit.h5
  contains out "why no plan: the cube reached"
  # ... and where the search got nearest the goal: /closest, nearest first, as info says.
  contains out "nearest the goal: "
  /usr/bin/python3 - limit.h5 <<'PY' || fail "/closest is not the nodes nearest the goal, nearest first"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1]) as f:
    c = f["/closest"]
    cost = c["cost_to_go"][:]
    assert 1 <= len(cost) <= 10 and np.all(np.diff(cost) >= 0), cost
    assert c["q"].shape == (len(cost), f["/trajectory/q"].shape[1]) and c["object_pose"].shape == (len(cost), 7)
    names = [n.decode() if isinstance(n, bytes) else n for n in f["/modes/name"][:]]
    assert all(0 <= m < len(names) for m in c["mode"][:])
PY
  expect 0 "$dcgplan" info limit.h5 --json
  contains out '"diagnosis": "the cube reached'
  contains out '"closest": ['; contains out '"cost_to_go": '
  # No plan, nothing to export: exit 2, no folder made, no file.
  expect 2 "$dcgplan" export limit.h5 --joint-trajectory never; contains err "no trajectory to export"
  expect 2 "$dcgplan" export limit.h5 --csv never.csv; contains err "no trajectory to export"
  [ ! -e never ] && [ ! -e never.csv ] || fail "a refused export left a file or a folder"
  # --log-level debug: every transition tried, with its outcome.
  expect 1 "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --time-limit 0.5 --log-level debug -o debug.h5
  grep -Eq "transition table:-z -> A:[-+][xyz] from t = [0-9.]+ s: (switched|hopeless|no_grasp|unreachable|collision)" err ||
    fail "no transition logged at --log-level debug: $(head -c 2000 err)"
  # A start in collision is bad input: exit 2, the pair named, no file.
  expect 2 "$dcgplan" run "$src/tests/data/scenarios/start_in_collision.yaml" -o bad.h5
  contains err "start_in_collision.yaml:9:12: robots[0].start: invalid start state: A/link_7 and obstacle/crate are in collision"
  # validate checks the start state as run does, with the same message
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/start_in_collision.yaml"
  contains err "start_in_collision.yaml:9:12: robots[0].start: invalid start state: A/link_7 and obstacle/crate are in collision"
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/cube_in_obstacle.yaml"
  contains err "cube_in_obstacle.yaml:11:15: object.start_pose: invalid start state: cube and obstacle/block are in collision"
  [ ! -e bad.h5 ] || fail "a refused run wrote a file"
  # A goal out of every robot's reach: refused by validate and by run, before planning.
  # A cube the tool's origin reaches but no grasp pose does: refused, naming the robot and the grasp.
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/cube_near_base.yaml"
  contains err "cube_near_base.yaml:14:15: object.start_pose: no robot can take a grasp of the cube at (-0.55, 0.4, 0.03): A: no grasp pose with the palm on +z (inverse kinematics of position and orientation, and of the pre-grasp pose, fails)"
  expect 2 "$dcgplan" run "$src/tests/data/scenarios/cube_near_base.yaml" -o bad.h5
  contains err "no robot can take a grasp of the cube"
  # A goal the tool's origin reaches but no grasp of the cube resting there does; a face up that
  # no sequence of grasps, hand-overs and placements can turn the cube to.
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/goal_near_base.yaml"
  contains err "goal_near_base.yaml:21:3: goal: no robot can put the cube down in the goal region at (-0.55, 0.4, 0.03) holding it by any grasp, with -z down on table: A: no grasp pose with the palm on +z"
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/goal_side_up.yaml"
  contains err "goal_side_up.yaml:36:12: goal.up_face: the grippers cannot turn the cube to rest with +x up"
  contains err "the faces that can end up: +z, -z"
  expect 2 "$dcgplan" run "$src/tests/data/scenarios/goal_side_up.yaml" -o bad.h5
  contains err "goal.up_face: the grippers cannot turn the cube to rest with +x up"
  [ ! -e bad.h5 ] || fail "a refused run wrote a file"
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/unreachable_goal.yaml"
  contains err "unreachable_goal.yaml:20:3: goal: no robot's tool reaches the goal region"
  expect 2 "$dcgplan" run "$src/tests/data/scenarios/unreachable_goal.yaml" -o bad.h5
  contains err "unreachable_goal.yaml:20:3: goal: no robot's tool reaches the goal region"
  [ ! -e bad.h5 ] || fail "a refused run wrote a file"
  expect 2 "$dcgplan" validate "$src/tests/data/scenarios/unreachable_start.yaml"
  contains err "object.start_pose: no robot's tool reaches the cube at (0.75, 0.5, 0.03)"
  # An output folder that does not exist: refused before planning.
  expect 2 "$dcgplan" run "$src/tests/data/scenarios/one_arm.yaml" -o "$work/no/such/folder/x.h5"
  # A bad scenario: exit 2, no file.
  expect 2 "$dcgplan" run "$src/tests/data/invalid/negative-size.yaml" -o bad.h5
  [ ! -e bad.h5 ] || fail "a refused run wrote a file"
  ;;
torques)
  # One thread and a seed make the plans the same however loaded the machine is (a sanitizer build
  # is 10-30 times slower): the time limit is there only to end a search that has gone wrong.
  # Weak motors: with torque limits (the default) the plan keeps within them; without, the same
  # seed's plan exceeds them, run still reports it (it promised no torques) and verify refuses it.
  weak=$src/tests/data/scenarios/weak_motors.yaml
  expect 0 "$dcgplan" run "$weak" --threads 1 --seed 1 --time-limit 600 -o limited.h5; contains err "torque limits"
  expect 0 "$dcgplan" verify limited.h5; contains out "largest torque of A"
  expect 0 "$dcgplan" verify --independent limited.h5; contains out "largest torque of A"
  expect 0 "$dcgplan" info --csv limited.h5
  ratio=$(/usr/bin/python3 -c 'import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))["max_torque_ratio"])' out)
  /usr/bin/python3 -c "import sys; r = float(sys.argv[1]); sys.exit(0 if 0.97 <= r <= 0.98 + 1e-6 else 1)" "$ratio" ||
    fail "max_torque_ratio $ratio: expected at the limit less the 2 % margin, not above"
  expect 0 "$dcgplan" run "$weak" --threads 1 --seed 1 --time-limit 600 --no-torque-limits -o unlimited.h5
  expect 1 "$dcgplan" verify unlimited.h5; contains out "torque_limit:"; contains out "exceeds its effort limit"
  expect 1 "$dcgplan" verify --independent unlimited.h5; contains out "torque_limit:"; contains out "exceeds its effort limit"
  # A robot without inertials: torque limits off by default, an error where they are asked for.
  /usr/bin/python3 - "$src/scenarios/robots/iiwa14_gripper.urdf" massless.urdf <<'PY'
import re, sys
text = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r"\s*<inertial>.*?</inertial>", "", text, flags=re.S))
PY
  grep -q "<inertial>" massless.urdf && fail "massless.urdf still has inertials"
  sed "s|urdf: .*|urdf: $PWD/massless.urdf|" "$src/tests/data/scenarios/one_arm.yaml" >massless.yaml
  expect 0 "$dcgplan" validate massless.yaml
  expect 2 "$dcgplan" run massless.yaml --torque-limits -o never.h5; contains err "no torque limits possible: robot 'A' has no mass"
  [ ! -e never.h5 ] || fail "a refused run wrote its result file"
  printf 'controller: {torque_limits: true}\n' >>massless.yaml
  expect 2 "$dcgplan" validate massless.yaml; contains err "controller.torque_limits: no torque limits possible"
  ;;
execute)
  expect 0 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads 1 --seed 1 --time-limit 600 -o plan.h5
  expect 0 "$dcgplan" execute plan.h5 --trials 6 --perturb cube_position=0.02 --perturb start_q=0.05 --json --out-dir trials
  /usr/bin/python3 - out <<'PY' || fail "execute --json lacks a key or counts wrongly"
import json, sys
d = json.load(open(sys.argv[1]))
for key in ("trials", "succeeded", "success_rate", "redraws", "replans", "failures", "execution_time_s"):
    assert key in d, key
assert d["trials"] == 6 and 0 <= d["succeeded"] <= 6
assert d["succeeded"] + sum(d["failures"].values()) == 6
assert set(d["execution_time_s"]) == {"median", "max"}
PY
  [ "$(ls trials | wc -l)" -eq 6 ] || fail "expected trial-000.h5 .. trial-005.h5"
  for f in trials/trial-*.h5; do
    outcome=$(attr "$f" /result/execution_outcome)
    if [ "$outcome" = succeeded ]; then
      expect 0 "$dcgplan" verify "$f"
      expect 0 "$dcgplan" verify --independent "$f"
      [ "$(attr "$f" /result/status)" = solved ] || fail "$f succeeded but its status is not solved"
    fi
  done
  expect 0 "$dcgplan" info trials/trial-000.h5
  expect 0 "$dcgplan" execute plan.h5 --trials 3 --mode open-loop; contains out "open-loop, 3 trials"
  expect 2 "$dcgplan" execute plan.h5 --perturb cube_size=0.1; contains err "unknown perturbation 'cube_size'"
  expect 2 "$dcgplan" execute plan.h5 --perturb cube_yaw=-0.1; contains err "must not be negative"
  expect 2 "$dcgplan" execute plan.h5 --perturb cube_yaw; contains err "expected NAME=SIZE"
  expect 2 "$dcgplan" execute plan.h5 --trials 0
  expect 2 "$dcgplan" execute plan.h5 --mode sideways
  expect 2 "$dcgplan" execute plan.h5 --mode open-loop --replan; contains err "closed loop"
  expect 2 "$dcgplan" execute does-not-exist.h5
  expect 1 "$dcgplan" execute plan.h5 --trials 2 --perturb cube_position=100; contains err "no trial could be drawn"
  expect 1 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads 1 --time-limit 0.001 -o unsolved.h5
  expect 2 "$dcgplan" execute unsolved.h5; contains err "no plan to execute"
  expect 2 "$dcgplan" execute plan.h5 --perturb cube_size=1 --out-dir never
  [ ! -e never ] || fail "a refused execution created its output folder"
  ;;
simulate)
  expect 0 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads 1 --seed 1 --time-limit 600 -o plan.h5
  expect 0 "$dcgplan" simulate plan.h5; contains out "physics agrees with the plan"; contains out "goal        reached"
  expect 0 "$dcgplan" simulate plan.h5 --json --settle 0.5 -o sim.h5
  /usr/bin/python3 - out <<'PY' || fail "simulate --json lacks a key or disagrees with its exit code"
import json, sys
d = json.load(open(sys.argv[1]))
for key in ("goal_reached", "max_torque_ratio", "max_tracking_error_m", "contacts", "final_object_pose", "failures", "robots"):
    assert key in d, key
assert d["goal_reached"] is True and d["failures"] == [] and d["contacts"] == []
assert 0 < d["max_torque_ratio"] <= 1 and 0 < d["max_tracking_error_m"] < 0.01
assert len(d["final_object_pose"]) == 7 and abs(d["simulated_s"] - d["plan_duration_s"] - 0.5) < 1e-9
PY
  expect 0 "$dcgplan" info sim.h5; contains out "simulate plan.h5"
  expect 0 "$dcgplan" view sim.h5 -o sim.html
  # Physics disagrees: the table 5 cm lower than where the plan has it (the cube drops at the
  # start, the gripper closes where it was): exit 1, saying so.
  cp plan.h5 lowered.h5
  /usr/bin/python3 - lowered.h5 <<'PY' || fail "could not lower the table"
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    pose = f["/world/surfaces/table"].attrs["pose"]
    pose[2] -= 0.05
    f["/world/surfaces/table"].attrs["pose"] = pose
PY
  expect 1 "$dcgplan" simulate lowered.h5; contains out "physics disagrees with the plan"; contains out "MISSED"; contains out "failed      goal"
  # Bad input: exit 2, a message naming the file, nothing written.
  expect 2 "$dcgplan" simulate does-not-exist.h5 -o never.h5; contains err "does-not-exist.h5"
  expect 1 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads 1 --time-limit 0.001 -o unsolved.h5
  expect 2 "$dcgplan" simulate unsolved.h5 -o never.h5; contains err "unsolved.h5: plan: the result file has no trajectory"
  expect 2 "$dcgplan" simulate plan.h5 --settle -1
  cp plan.h5 massless.h5
  /usr/bin/python3 - massless.h5 <<'PY' || fail "could not strip the inertials"
import re, sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    ds = f["/world/robots/B/urdf"]
    text = ds[()].decode() if isinstance(ds[()], bytes) else ds[()]
    del f["/world/robots/B/urdf"]
    f.create_dataset("/world/robots/B/urdf", data=re.sub(r"<inertial>.*?</inertial>", "", text, flags=re.S), dtype=h5py.string_dtype())
PY
  expect 2 "$dcgplan" simulate massless.h5 -o never.h5; contains err "massless.h5: robot: robot B"; contains err "lacks <inertial>"
  [ ! -e never.h5 ] || fail "a refused simulation wrote a file"
  ;;
interrupt)
  # Ctrl-C (SIGINT): the result is written with status "interrupted", exit code 130.
  "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --time-limit 60 -o stopped.h5 >out 2>err &
  pid=$!
  sleep 1.5
  kill -INT "$pid"
  wait "$pid"
  code=$?
  [ "$code" -eq 130 ] || { cat err >&2; fail "interrupted run exited $code, expected 130"; }
  [ "$(attr stopped.h5 /result/status)" = interrupted ] || fail "status is not interrupted"
  # kill (SIGTERM, also Slurm's time limit) and a closed terminal (SIGHUP) stop it alike, exit 128 + signal.
  for signal in TERM:143 HUP:129; do
    "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --time-limit 60 -o "stopped-${signal%:*}.h5" >out 2>err &
    pid=$!
    sleep 1.5
    kill "-${signal%:*}" "$pid"
    wait "$pid"
    code=$?
    [ "$code" -eq "${signal#*:}" ] || { cat err >&2; fail "run stopped by SIG${signal%:*} exited $code, expected ${signal#*:}"; }
    [ "$(attr "stopped-${signal%:*}.h5" /result/status)" = interrupted ] || fail "SIG${signal%:*}: status is not interrupted"
    grep -q "SIG${signal%:*} received" err || { cat err >&2; fail "SIG${signal%:*}: no message says why the run stopped"; }
  done
  # Killed outright: nothing under the final name, no temporary file left in the folder.
  "$dcgplan" run "$src/tests/data/scenarios/enclosed_goal.yaml" --time-limit 60 -o killed.h5 >out 2>err &
  pid=$!
  sleep 1.5
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null
  [ ! -e killed.h5 ] || fail "a killed run left killed.h5"
  ls -a | grep -q 'killed' && fail "a killed run left a temporary file: $(ls -a)"
  ;;
objects)
  # Several objects: validate checks each, modes shows their modes and the product, run refuses.
  expect 0 "$dcgplan" validate "$src/tests/data/scenarios/two_cubes.yaml"
  contains out "2 objects of 24 modes each"
  expect 0 "$dcgplan" modes "$src/tests/data/scenarios/two_cubes.yaml"
  contains out "2 objects (red, blue)"
  contains out "(504 modes)"
  contains out "each object: 24 modes, 150 edges"
  expect 0 "$dcgplan" modes "$src/tests/data/scenarios/two_cubes.yaml" --dot
  [ "$(grep -c ' -- ' out)" -eq 150 ] || fail "expected the 150 DOT edges of one object's graph"
  expect 2 "$dcgplan" run "$src/tests/data/scenarios/two_cubes.yaml" -o two.h5
  contains err "two_cubes.yaml:23:5: objects[1]: dcgplan plans one object, this scenario has 2"
  [ -e two.h5 ] && fail "a refused run wrote its output file"
  # A list of one object is the one-object form: the same plan as benchmark 1's, sample for sample.
  expect 0 "$dcgplan" run "$src/scenarios/benchmark1.yaml" --threads 1 --seed 3 -o single.h5
  expect 0 "$dcgplan" run "$src/tests/data/scenarios/benchmark1_listed.yaml" --threads 1 --seed 3 -o listed.h5
  /usr/bin/python3 - single.h5 listed.h5 <<'PY' || fail "benchmark 1 as a list of one object planned differently"
import sys
import h5py
import numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
compared = 0
for group in ("trajectory", "plan", "modes"):
    for name, data in a[group].items():
        if not isinstance(data, h5py.Dataset):
            continue
        x, y = data[()], b[group][name][()]
        same = np.array_equal(x, y, equal_nan=x.dtype.kind == "f") if isinstance(x, np.ndarray) else x == y
        if not same:
            sys.exit(f"/{group}/{name} differs")
        compared += 1
sys.exit(0 if compared > 10 else "too few datasets compared")
PY
  ;;
*) fail "unknown check $check" ;;
esac
echo "cli $check: OK"
