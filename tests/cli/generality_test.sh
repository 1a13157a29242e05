#!/usr/bin/env bash
# generality_test.sh DCGPLAN SOURCE_DIR SCENARIO SEED: plans one scenario of the generality suite
# (tests/data/generality) with one thread (bit-for-bit reproducible) and checks that `run` exits
# 0, that its result says "solved" and that both verifiers accept it (`dcgplan verify` and
# `dcgplan verify --independent`), then runs the scenario's own checks if it has some.
set -uo pipefail
dcgplan=$1 src=$2 scenario=$3 seed=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$dcgplan" run "$src/tests/data/generality/$scenario.yaml" -o "$work/result.h5" --threads 1 --seed "$seed" \
  --log-level warn 2>"$work/log"
code=$?
[ "$code" -eq 0 ] || { cat "$work/log" >&2; fail "run exited $code, expected 0 (solved)"; }
"$dcgplan" info "$work/result.h5" | grep -q "status solved" || fail "the result does not say solved"
"$dcgplan" verify "$work/result.h5" >"$work/verify" 2>&1 || { cat "$work/verify" >&2; fail "verify rejects the plan"; }
grep -q "OK: no violations" "$work/verify" || fail "verify did not report OK"
"$dcgplan" verify --independent "$work/result.h5" >"$work/independent" 2>&1 ||
  { cat "$work/independent" >&2; fail "verify --independent rejects the plan"; }
grep -q "OK: no violations" "$work/independent" || fail "verify --independent did not report OK"
# A scenario's own checks of the plan, when it has them (generality_checks/SCENARIO.py RESULT DCGPLAN).
checks=$src/tests/cli/generality_checks/$scenario.py
if [ -f "$checks" ]; then
  /usr/bin/python3 "$checks" "$work/result.h5" "$dcgplan" || fail "$(basename "$checks") rejects the plan"
fi
echo "$scenario seed $seed: solved and verified by both verifiers"
