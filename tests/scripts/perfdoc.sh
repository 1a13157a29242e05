#!/usr/bin/env bash
# perfdoc.sh DCGPLAN SOURCE_DIR WORK_DIR: every table of docs/performance.md is what
# scripts/perfdoc.py makes of the CSV rows in docs/performance/; an edited number in the page, or
# in its rows, fails the check and names the table; regenerating restores the page.
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
need_python
PERFDOC=$SRC/scripts/perfdoc.py

expect_rc 0 "$PY" "$PERFDOC" --check
grep -q "tables agree" "$WORK/last.out" || fail "no agreement line"
tables=$(grep -c '^<!-- perfdoc:' "$SRC/docs/performance.md")
[[ $tables -ge 2 ]] || fail "docs/performance.md has $tables generated tables"
[[ $(wc -l <"$SRC/docs/performance.md") -lt 400 ]] || fail "docs/performance.md has 400 lines or more"

# A copy of the page and its rows, to edit.
cp "$SRC/docs/performance.md" "$WORK/performance.md"
cp -r "$SRC/docs/performance" "$WORK/performance"

# One number in the page's default table changed: the check fails and names the table.
"$PY" - "$WORK/performance.md" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
start = text.index("<!-- perfdoc:default -->")
row = re.compile(r"^\| 1 \| (\d+)/(\d+) \|", re.M).search(text, start)
assert row, "no row of benchmark 1 in the default table"
edited = text[:row.start(1)] + str(int(row.group(1)) - 1) + text[row.end(1):]
open(sys.argv[1], "w").write(edited)
PY
expect_rc 1 "$PY" "$PERFDOC" --check --doc "$WORK/performance.md"
grep -q "differ from their data: default" "$WORK/last.err" || fail "the edited table is not named"
expect_rc 0 "$PY" "$PERFDOC" --doc "$WORK/performance.md"
cmp -s "$WORK/performance.md" "$SRC/docs/performance.md" || fail "regenerating did not restore the page"

# One planning time in the rows changed: the page no longer agrees.
"$PY" - "$WORK/performance/default.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
rows[0]["planning_time_s"] = str(float(rows[0]["planning_time_s"]) * 10)
with open(sys.argv[1], "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
PY
expect_rc 1 "$PY" "$PERFDOC" --check --doc "$WORK/performance.md"
grep -q "default" "$WORK/last.err" || fail "an edited row is not reported"
echo "perfdoc: OK"
