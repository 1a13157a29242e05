#!/usr/bin/env bash
# determinism.sh DCGPLAN SOURCE_DIR WORK_DIR: `dcgplan run` twice with one thread and the same seed
# writes the same result file: every dataset and attribute equal (h5py), except what measures
# wall-clock time (planning and solver times, /progress, the creation time). A third run with
# another seed differs, so the comparison can fail.
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
need_python

one_arm=$SRC/tests/data/scenarios/one_arm.yaml
# The same command line in two folders (the command line is stored too).
for run in a b; do
  mkdir -p "$WORK/$run"
  (cd "$WORK/$run" && expect_rc 0 "$DCGPLAN" run "$one_arm" --threads 1 --seed 3 --save-tree -o r.h5)
done
mkdir -p "$WORK/other"
(cd "$WORK/other" && expect_rc 0 "$DCGPLAN" run "$one_arm" --threads 1 --seed 4 --save-tree -o r.h5)

compare=$(cat <<'PYEOF'
import sys, h5py, numpy as np
# Wall-clock measurements: they differ from run to run by nature.
TIMED = {"/progress"}
TIMED_ATTRS = {"created_utc", "planning_time_s", "first_solution_time_s", "qp_time_s",
               "kinematics_time_s", "distance_time_s", "wall_time_s"}

def walk(f):
    items = {}
    def visit(name, obj):
        path = "/" + name
        if any(path == t or path.startswith(t + "/") for t in TIMED):
            return
        if isinstance(obj, h5py.Dataset):
            items[path] = obj[()]
        for key, value in obj.attrs.items():
            if key not in TIMED_ATTRS:
                items[path + "@" + key] = value
    for key, value in f.attrs.items():
        if key not in TIMED_ATTRS:
            items["/@" + key] = value
    f.visititems(visit)
    return items

def same(x, y):
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape or x.dtype != y.dtype:
        return False
    # NaN marks "none" in some datasets (a transition's target_q): equal where both are NaN.
    return np.array_equal(x, y, equal_nan=x.dtype.kind == "f")

a, b = (walk(h5py.File(p, "r")) for p in sys.argv[1:3])
missing = sorted(set(a) ^ set(b))
differ = sorted(k for k in set(a) & set(b) if not same(a[k], b[k]))
for part in ("/trajectory/q", "/trajectory/u", "/plan/kind", "/tree/parent"):
    if not any(k.startswith(part) for k in a):
        print("no", part); sys.exit(1)
if missing or differ:
    print("only in one:", missing[:10], "different:", differ[:10]); sys.exit(1)
print(len(a), "datasets and attributes equal")
PYEOF
)
expect_rc 0 "$PY" -c "$compare" "$WORK/a/r.h5" "$WORK/b/r.h5"
cat "$WORK/last.out"
# Another seed: the comparison must see the difference.
expect_rc 1 "$PY" -c "$compare" "$WORK/a/r.h5" "$WORK/other/r.h5"
grep -q "different:" "$WORK/last.out" || fail "seeds 3 and 4 gave equal files: $(cat "$WORK/last.out")"
echo "PASS"
