#!/usr/bin/env bash
# torque_sweep.sh DCGPLAN SOURCE_DIR WORK_DIR: scripts/torque_sweep.sh plans weak_motors with and
# without torque limits for two seeds, verifies each result with both verifiers and writes
# torques.csv and the table: the rows agree with the result files, the plans with torque limits
# keep within them, the ones without exceed them and fail both verifiers; a second call keeps the
# results (resume).
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
need_python

weak=$SRC/tests/data/scenarios/weak_motors.yaml
check "torque_sweep.sh runs" "$SRC/scripts/torque_sweep.sh" --seeds 1-2 --threads 1 --out "$WORK/sweep" "$weak" >"$WORK/table.txt"
for setting in on off; do
  for seed in 1 2; do
    [[ -f $WORK/sweep/$setting/weak_motors-s$seed.h5 ]] || fail "no result for $setting, seed $seed"
  done
done
check "the table names the scenario" grep -q "^| weak_motors | 2/2 / 2/2 |" "$WORK/table.txt"
check "torques.csv against the results" "$PY" - "$WORK/sweep/torques.csv" "$DCGPLAN" <<'PY'
import csv, subprocess, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, rows
for r in rows:
    assert r["status"] == "solved", r
    file = r["file"]
    rc = subprocess.run([sys.argv[2], "verify", file], capture_output=True).returncode
    assert str(rc) == r["verify_rc"], (file, rc, r["verify_rc"])
    assert r["independent_rc"] == r["verify_rc"], r  # the independent verifier judges alike
    ratio = float(r["max_torque_ratio"])
    if r["torque_limits"] == "on":
        assert ratio <= 1 + 1e-6 and rc == 0, r
    else:
        assert ("/off/" in file) and ratio > 1 and rc == 1, r
print("torques.csv: 4 rows agree")
PY
before=$(stat -c %Y "$WORK/sweep/on/weak_motors-s1.h5")
check "a second call resumes" "$SRC/scripts/torque_sweep.sh" --seeds 1-2 --threads 1 --out "$WORK/sweep" "$weak" >/dev/null
[[ $(stat -c %Y "$WORK/sweep/on/weak_motors-s1.h5") == "$before" ]] || fail "a kept result was planned again"
echo "torque_sweep: OK"
