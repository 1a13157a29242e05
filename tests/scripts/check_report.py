#!/usr/bin/python3
"""check_report.py SUMMARY.csv REPORT_OUTPUT: the Markdown table printed by scripts/report.py
against statistics computed here, independently, from summary.csv with csv and statistics.

Groups are (scenario, planner, strategy, threads); times are over the solved runs: mean [standard error of
the mean = sample standard deviation / sqrt(k)], median; success = solved / n. Cells are printed
with two decimals, so values must agree to within half a unit of the last digit.
"""
import csv
import math
import re
import statistics
import sys

TOL = 0.005 + 1e-9


def fail(msg):
    print(f"check_report: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def expected_groups(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    groups = {}
    for r in rows:
        if r["status"] == "interrupted":
            continue
        key = (r["scenario"], r.get("planner") or "dcg", r.get("strategy") or "default", number(r["threads"]))
        groups.setdefault(key, []).append(r)
    out = {}
    for key, members in groups.items():
        solved = [r for r in members if r["status"] == "solved"]
        def stats(col):
            v = [number(r[col]) for r in solved]
            if not v:
                return None
            sem = statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else None
            return (statistics.mean(v), sem, statistics.median(v))
        out[key] = {"n": len(members), "solved": len(solved),
                    "planning": stats("planning_time_s"), "execution": stats("execution_time_s")}
    return out


def parse_table(path):
    # The first table of the output (a second one, of route bounds, may follow).
    lines = []
    for l in open(path, encoding="utf-8"):
        if l.strip().startswith("|"):
            lines.append(l.strip())
        elif lines:
            break
    if len(lines) < 2:
        fail("no Markdown table in the report output")
    cells = [[c.strip() for c in l.strip("|").split("|")] for l in lines]
    head, sep, body = cells[0], cells[1], cells[2:]
    if not all(re.fullmatch(r":?-+:?", c) for c in sep):
        fail(f"second table line is not a separator: {lines[1]}")
    for row in body:
        if len(row) != len(head):
            fail(f"row with {len(row)} cells under a header of {len(head)}: {row}")
    return head, body


def check_mean_sem(cell, stats, what):
    if stats is None:
        if cell != "–":
            fail(f"{what}: '{cell}', expected '–' (no solved run)")
        return
    m = re.fullmatch(r"(-?\d+\.\d\d) \[(\d+\.\d\d|–)\]", cell)
    if not m:
        fail(f"{what}: '{cell}' is not 'MEAN [SEM]'")
    mean, sem, _ = stats
    if abs(float(m.group(1)) - mean) > TOL:
        fail(f"{what}: mean {m.group(1)}, expected {mean:.6f}")
    if sem is None:
        if m.group(2) != "–":
            fail(f"{what}: SEM {m.group(2)} of a single run, expected '–'")
    elif m.group(2) == "–" or abs(float(m.group(2)) - sem) > TOL:
        fail(f"{what}: SEM {m.group(2)}, expected {sem:.6f}")


def check_median(cell, stats, what):
    if stats is None:
        if cell != "–":
            fail(f"{what}: median '{cell}', expected '–'")
        return
    if not re.fullmatch(r"-?\d+\.\d\d", cell) or abs(float(cell) - stats[2]) > TOL:
        fail(f"{what}: median '{cell}', expected {stats[2]:.6f}")


def main():
    summary, report = sys.argv[1], sys.argv[2]
    expected = expected_groups(summary)
    head, body = parse_table(report)
    want_head_tail = ["planning time [s]", "median", "execution time [s]", "median", "success", "n"]
    if head[0] != "benchmark" or head[-6:] != want_head_tail:
        fail(f"unexpected header {head}")
    key_cols = head[:-6]
    planners = {k[1] for k in expected}
    strategies = {k[2] for k in expected}
    threads = {k[3] for k in expected}
    if ("planner" in key_cols) != (len(planners) > 1 or planners != {"dcg"}):
        fail(f"planner column shown: {'planner' in key_cols}, planners {planners}")
    if ("strategy" in key_cols) != (len(strategies) > 1 or strategies != {"default"}):
        fail(f"strategy column shown: {'strategy' in key_cols}, strategies {strategies}")
    if ("threads" in key_cols) != (len(threads) > 1):
        fail(f"threads column shown: {'threads' in key_cols}, thread counts {threads}")
    seen = []
    for row in body:
        scenario = row[0]
        planner = row[key_cols.index("planner")] if "planner" in key_cols else next(iter(planners))
        strategy = row[key_cols.index("strategy")] if "strategy" in key_cols else next(iter(strategies))
        thr = float(row[key_cols.index("threads")]) if "threads" in key_cols else next(iter(threads))
        key = (scenario, planner, strategy, thr)
        if key not in expected:
            fail(f"table row {key} is not a group of the CSV")
        if key in seen:
            fail(f"group {key} twice")
        seen.append(key)
        e = expected[key]
        what = "/".join(str(k) for k in key)
        planning, pmed, execution, emed, success, n = row[-6:]
        check_mean_sem(planning, e["planning"], what + " planning time")
        check_median(pmed, e["planning"], what + " planning time")
        check_mean_sem(execution, e["execution"], what + " execution time")
        check_median(emed, e["execution"], what + " execution time")
        m = re.fullmatch(r"(\d+) % \((\d+)/(\d+)\)", success)
        if not m or int(m.group(2)) != e["solved"] or int(m.group(3)) != e["n"]:
            fail(f"{what}: success '{success}', expected {e['solved']}/{e['n']}")
        if abs(int(m.group(1)) - 100.0 * e["solved"] / e["n"]) > 0.5 + 1e-9:
            fail(f"{what}: success rate {m.group(1)} %, expected {100.0 * e['solved'] / e['n']:.1f}")
        if n != str(e["n"]):
            fail(f"{what}: n {n}, expected {e['n']}")
    if set(seen) != set(expected):
        fail(f"groups missing from the table: {set(expected) - set(seen)}")
    # Benchmarks in natural order (benchmark2 before benchmark10).
    def nat(s):
        return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", s)]
    order = [nat(k[0]) for k in seen]
    if order != sorted(order):
        fail(f"benchmarks not in order: {[k[0] for k in seen]}")
    print(f"check_report: {len(seen)} table rows agree with {summary}")


if __name__ == "__main__":
    main()
