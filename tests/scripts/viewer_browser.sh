#!/usr/bin/env bash
# viewer_browser.sh DCGPLAN SOURCE_DIR WORK_DIR: dcgplan view and export end to end. Plans
# benchmark 3 (one thread, seed 1), benchmark 1, two goals with an orientation (an up face, a yaw
# range) and a scenario without a solution (for 2 s), writes their pages (and the start state of
# benchmark 3's scenario, and of two Pandas when the Panda's description is found: on
# ROS_PACKAGE_PATH or in DCGPLAN_ROBOTS_DIR, which CMake sets when the robots folder exists, and
# then the page is required), checks them in headless Chromium (viewer_browser.py), checks the .glb
# with the Khronos glTF validator and the CSV against /trajectory (h5py). Leaves the screenshots
# in WORK_DIR (viewer_benchmark3.png is the README's picture). Chromium, the validator and
# Pillow come from scripts/install-deps.sh; without them the test is skipped, under CI=true it fails.
source "$(dirname "$0")/lib.sh"

CHROMIUM=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
NODE_MODULES=${DCGPLAN_NODE_MODULES:-$SRC/.tools/node/node_modules}
[[ -n $CHROMIUM ]] || skip "chromium not found (apt-get install chromium)"
command -v node >/dev/null || skip "node not found (apt-get install nodejs)"
[[ -f $NODE_MODULES/gltf-validator/package.json ]] || skip "the npm package gltf-validator is not in $NODE_MODULES (scripts/install-deps.sh installs it)"
"$PY" -c "import h5py, numpy, PIL" 2>/dev/null || skip "$PY lacks h5py, numpy or PIL (python3-pil)"
[[ -f /usr/share/javascript/three/three.min.js || -n ${DCGPLAN_THREE_DIR:-} ]] || skip "three.js not found (apt-get install libjs-three)"

cd "$WORK"
start=$(date +%s%N)
expect_rc 0 "$DCGPLAN" run "$SRC/scenarios/benchmark3.yaml" --threads 1 --seed 1 -o benchmark3.h5 --log-level warn
expect_rc 0 "$DCGPLAN" run "$SRC/scenarios/benchmark1.yaml" --threads 1 --seed 1 -o benchmark1.h5 --log-level warn
expect_rc 0 "$DCGPLAN" run "$SRC/scenarios/benchmark1.yaml" --threads 1 --seed 1 -o benchmark1_tree.h5 --save-tree --log-level warn
# Goals with an orientation, and a run that finds no plan (its nodes nearest the goal in /closest).
expect_rc 0 "$DCGPLAN" run "$SRC/tests/data/generality/goal_yaw_range.yaml" --threads 1 --seed 1 -o goal_yaw_range.h5 --log-level warn
expect_rc 0 "$DCGPLAN" run "$SRC/tests/data/generality/goal_up_face.yaml" --threads 1 --seed 1 -o goal_up_face.h5 --log-level warn
expect_rc 1 "$DCGPLAN" run "$SRC/tests/data/scenarios/enclosed_goal.yaml" --threads 1 --seed 1 --time-limit 2 -o failed.h5 --log-level warn
planned=$(date +%s%N)

expect_rc 0 "$DCGPLAN" view benchmark3.h5 -o benchmark3.html --verify
expect_rc 0 "$DCGPLAN" view "$SRC/scenarios/benchmark3.yaml" -o benchmark3_start.html
expect_rc 0 "$DCGPLAN" view benchmark1.h5 -o benchmark1.html
expect_rc 0 "$DCGPLAN" view benchmark1_tree.h5 -o benchmark1_tree.html
expect_rc 0 "$DCGPLAN" view goal_yaw_range.h5 -o goal_yaw_range.html
expect_rc 0 "$DCGPLAN" view goal_up_face.h5 -o goal_up_face.html
expect_rc 0 "$DCGPLAN" view failed.h5 -o failed.html
# Two robots of one URDF with white meshes: the page must tell them apart.
# DCGPLAN_ROBOTS_DIR is set (by CMake) when the robots folder exists: then the page is required.
ROBOTS=${DCGPLAN_ROBOTS_DIR:-}
panda_path=$ROBOTS${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}
for dir in ${panda_path//:/ }; do
  if [[ -f $dir/example-robot-data/robots/panda_description/urdf/panda.urdf ]]; then
    cp "$SRC/tests/data/generality/two_pandas.yaml" two_pandas.yaml
    ROS_PACKAGE_PATH=$panda_path expect_rc 0 "$DCGPLAN" view two_pandas.yaml -o two_pandas.html
    break
  fi
done
if [[ ! -f two_pandas.html ]]; then
  [[ -z $ROBOTS ]] || fail "the robots folder $ROBOTS holds no Panda (example-robot-data): two Pandas cannot be checked"
  echo "no robots folder configured and no Panda on ROS_PACKAGE_PATH: two Pandas not checked"
fi
grep -qF "$(head -c 200 "${DCGPLAN_THREE_DIR:-/usr/share/javascript/three}/three.min.js")" benchmark1.html \
  || fail "the page does not embed three.js"
grep -Eq '(src|href)="(https?:)?//' benchmark1.html && fail "the page loads something from the network"
viewed=$(date +%s%N)

# In the browser.
"$PY" "$HERE/viewer_browser.py" "$CHROMIUM" "$WORK" || fail "the pages do not show what the result files hold"
cp benchmark3_view.png viewer_benchmark3.png
browsed=$(date +%s%N)

# The glTF binary through the Khronos validator: no errors.
expect_rc 0 "$DCGPLAN" export benchmark3.h5 --gltf benchmark3.glb --csv benchmark3.csv
rc=0
node "$HERE/validate_gltf.js" "$NODE_MODULES" benchmark3.glb >benchmark3.glb.report.json 2>validator.err || rc=$?
[[ $rc -le 1 ]] || { cat validator.err >&2; fail "the glTF validator did not run"; }
"$PY" - benchmark3.glb.report.json <<'PYEOF' || fail "the glTF validator reports errors"
import json, sys
report = json.load(open(sys.argv[1]))
issues = report["issues"]
info = report.get("info", {})
print(f"gltf_validator {report.get('validatorVersion', '?')}: {issues['numErrors']} errors, "
      f"{issues['numWarnings']} warnings, {issues['numInfos']} infos; {info.get('animationCount', '?')} animation(s), "
      f"{info.get('drawCallCount', '?')} draw calls, {info.get('totalVertexCount', '?')} vertices")
for message in issues["messages"]:
    if message["severity"] == 0:
        print("  error:", message["code"], message.get("pointer", ""), message["message"])
sys.exit(1 if issues["numErrors"] else 0)
PYEOF

# The CSV against /trajectory.
"$PY" - benchmark3.csv benchmark3.h5 <<'PYEOF' || fail "the CSV does not hold /trajectory's numbers"
import csv, sys
import h5py
import numpy as np
text = lambda v: v.decode() if isinstance(v, bytes) else str(v)
rows = list(csv.reader(open(sys.argv[1])))
header, body = rows[0], rows[1:]
with h5py.File(sys.argv[2], "r") as f:
    tr = f["trajectory"]
    joints = [text(n) for n in tr.attrs["joint_names"]]
    modes = [text(m) for m in f["modes/name"][()]]
    assert header == ["t"] + joints + ["cube_" + c for c in ("x", "y", "z", "qw", "qx", "qy", "qz")] + ["mode"], header
    assert len(body) == len(tr["t"]), (len(body), len(tr["t"]))
    numbers = np.array([[float(v) for v in r[:-1]] for r in body])
    assert np.array_equal(numbers[:, 0], tr["t"][()]), "t differs"
    assert np.array_equal(numbers[:, 1:1 + len(joints)], tr["q"][()]), "q differs"
    assert np.array_equal(numbers[:, 1 + len(joints):], tr["object_pose"][()]), "the cube pose differs"
    assert [r[-1] for r in body] == [modes[m] for m in tr["mode"][()]], "modes differ"
    print(f"CSV: {len(body)} rows x {len(header)} columns equal to /trajectory")
PYEOF

# A run without a solution: the page shows its start state.
expect_rc 1 "$DCGPLAN" run "$SRC/scenarios/benchmark3.yaml" --threads 1 --seed 1 --time-limit 0.001 -o unsolved.h5 --log-level warn
expect_rc 0 "$DCGPLAN" view unsolved.h5 -o unsolved.html --verify
grep -q "start state" "$WORK/last.err" || fail "view does not say that an unsolved run shows its start state"
grep -q '"status":"time_limit"' unsolved.html || fail "the unsolved run's page does not show its status"

# Bad input: a clear error, exit 2, no file written.
expect_rc 2 "$DCGPLAN" view missing.h5 -o missing.html
[[ ! -e missing.html ]] || fail "a page was written for a missing file"
grep -q "missing.h5" "$WORK/last.err" || fail "the error does not name the file"
printf 'name: broken\nrobots: [\n' >broken.yaml
expect_rc 2 "$DCGPLAN" view broken.yaml -o broken.html
grep -Eq "broken.yaml:[0-9]+:[0-9]+" "$WORK/last.err" || fail "no FILE:LINE:COLUMN for a broken scenario"
[[ ! -e broken.html ]] || fail "a page was written for a broken scenario"
expect_rc 2 "$DCGPLAN" export benchmark3.h5
expect_rc 2 "$DCGPLAN" export broken.yaml --gltf broken.glb
[[ ! -e broken.glb ]] || fail "a glb was written for a bad file"
DCGPLAN_THREE_DIR=$WORK/nowhere expect_rc 1 "$DCGPLAN" view benchmark1.h5 -o nothree.html
grep -q "libjs-three" "$WORK/last.err" || fail "a missing three.js is not explained"
[[ ! -e nothree.html ]] || fail "a page was written without three.js"
ls -a | grep -q '\.tmp-' && fail "a temporary file was left behind"

done_at=$(date +%s%N)
ms() { echo "$((($2 - $1) / 1000000)) ms"; }
echo "times: planning $(ms "$start" "$planned"), pages $(ms "$planned" "$viewed"), browser $(ms "$viewed" "$browsed"), export and checks $(ms "$browsed" "$done_at")"
echo "viewer: all checks passed"
