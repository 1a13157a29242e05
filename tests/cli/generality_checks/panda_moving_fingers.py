"""Checks of a plan of panda_moving_fingers beyond the verifiers': where the moving fingers are.

Every grasp closes the taker's fingers on the 6 cm cube (each finger 3 cm from the hand's centre
line when it touches) before the mode switches; while a robot holds the cube they never close
farther; every placement opens them (0.04 m, kept 0.5 mm inside the limit) before it lets go.
MuJoCo agrees with the plan (`dcgplan simulate`: the fingers and their mimics are joints there),
and in worlds whose cube lies up to 1 cm from the scenario's (`dcgplan execute`) no finger is
pushed into the held cube or past its limit.

Usage: panda_moving_fingers.py RESULT.h5 DCGPLAN
"""
import json
import subprocess
import sys

import h5py

OPEN = 0.04 - 0.0005
TOUCHING = 0.03  # half the cube's edge
TOLERANCE = 0.001

with h5py.File(sys.argv[1], "r") as f:
    q = f["trajectory/q"][:]
    mode = f["trajectory/mode"][:]
    support = [s.decode() if isinstance(s, bytes) else s for s in f["modes/support"][:]]
    names = [n.decode() if isinstance(n, bytes) else n for n in f["trajectory"].attrs["joint_names"]]

finger = {robot: names.index(robot + "/panda_finger_joint1") for robot in ("A", "B")}
failures, grasps, releases, held = [], 0, 0, 0
for robot, column in finger.items():
    if abs(q[0, column] - 0.04) > 1e-9:
        failures.append(f"{robot} starts with its fingers at {q[0, column]:.4f} m, not at the start's 0.04")
for k in range(1, len(mode)):
    before, now = support[mode[k - 1]], support[mode[k]]
    if now in finger:
        held += 1
        value = q[k, finger[now]]
        if value < TOUCHING - TOLERANCE:
            failures.append(f"sample {k}: {now}'s fingers at {value:.4f} m reach into the cube it holds")
        if before != now:
            grasps += 1
            if abs(value - TOUCHING) > TOLERANCE:
                failures.append(f"sample {k}: {now} takes the cube with its fingers at {value:.4f} m, not closed on it")
    elif before in finger:
        releases += 1
        value = q[k, finger[before]]
        if abs(value - OPEN) > TOLERANCE:
            failures.append(f"sample {k}: {before} lets go of the cube with its fingers at {value:.4f} m, not open")
if grasps < 2 or releases < 1 or held < 50:
    failures.append(f"{grasps} grasps, {releases} releases, {held} held samples: too few to check")
simulated = subprocess.run([sys.argv[2], "simulate", sys.argv[1]], capture_output=True, text=True)
if simulated.returncode != 0 or "physics agrees with the plan" not in simulated.stdout:
    failures.append("dcgplan simulate disagrees:\n" + simulated.stdout + simulated.stderr)
# Executed where the cube lies up to 1 cm off: the plan's joint-space motions may then put it
# beside the goal (missed_goal), but no trial may push a finger past its limit or into the cube.
executed = subprocess.run([sys.argv[2], "execute", sys.argv[1], "--trials", "8", "--perturb", "cube_position=0.01", "--json"],
                          capture_output=True, text=True)
try:
    summary = json.loads(executed.stdout)
    if set(summary["failures"]) & {"limit", "collision"}:
        failures.append(f"dcgplan execute: fingers failed trials: {summary['failures']}")
except (ValueError, KeyError):
    failures.append("dcgplan execute printed no summary:\n" + executed.stdout + executed.stderr)
if failures:
    print("\n".join(failures[:10]))
    sys.exit(1)
print(f"fingers: closed on the cube at all {grasps} grasps and in all {held} held samples, open at all {releases} releases")
