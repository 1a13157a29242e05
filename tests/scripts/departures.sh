#!/usr/bin/env bash
# departures.sh DCGPLAN SOURCE_DIR WORK_DIR: scripts/departures.sh runs --paper alone and with one
# switch each (two variants here, one seed, 1 s), merges the rows with their variant, each row's
# settings name its switch, and perfdoc's departures table reads the merged rows.
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
need_parallel
need_python
need_info_csv
expect_rc 0 "$SRC/scripts/departures.sh" --list
grep -q "^no-fail-fast  *--paper --controller fail_fast=false$" "$WORK/last.out" || fail "--list lacks no-fail-fast"

expect_rc 0 "$SRC/scripts/departures.sh" --seeds 1 --time-limit 1 --only "paper no-fail-fast" --out "$WORK/d"
"$PY" - "$WORK/d/departures.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
assert len(rows) == 10, len(rows)  # 2 variants x 5 benchmarks x 1 seed
for r in rows:
    assert r["preset"] == "paper", r
    want = "time_limit=1" + (" fail_fast=0" if r["variant"] == "no-fail-fast" else "")
    assert r["settings"] == want, (r["variant"], r["settings"])
assert [r["variant"] for r in rows] == ["paper"] * 5 + ["no-fail-fast"] * 5
PY
[[ $? -eq 0 ]] || fail "departures.csv"
mkdir -p "$WORK/page/performance"
cp "$WORK/d/departures.csv" "$WORK/page/performance/"
printf '<!-- perfdoc:departures -->\n<!-- /perfdoc:departures -->\n' >"$WORK/page/p.md"
expect_rc 0 "$PY" "$SRC/scripts/perfdoc.py" --doc "$WORK/page/p.md"
grep -q '^| `no-fail-fast` | ' "$WORK/page/p.md" || fail "no row of no-fail-fast in the table"
echo "departures: OK"
