#!/usr/bin/python3
"""check_ompl_log.py SUMMARY.csv LOG...: reads OMPL benchmark logs with a reader written from the
format's grammar in OMPL's documentation ("The benchmark logfile format", doc/markdown/benchmark.md:
preamble, then per planner its common properties, its run properties with their types, and one
line of "value; " fields per run) and checks every run against the sweep's summary.csv."""
import csv
import math
import sys


def read_log(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    at = [0]

    def line():
        text = lines[at[0]]
        at[0] += 1
        return text

    def peek():
        return lines[at[0]]

    def multi_line():
        assert line() == "<<<|", path
        text = []
        while peek() != "|>>>":
            text.append(line())
        line()
        return "\n".join(text)

    log = {"version": None}
    first = line()
    if not first.startswith("Experiment "):
        assert " version " in first, first
        log["version"] = first
        first = line()
    assert first.startswith("Experiment "), first
    log["experiment"] = first[len("Experiment "):]
    if peek().endswith(" experiment properties"):
        for _ in range(int(line().split()[0])):
            line()
    assert line().startswith("Running on ")
    assert line().startswith("Starting at ")
    log["setup"] = multi_line()
    if peek() == "<<<|":
        log["cpuinfo"] = multi_line()
    assert peek().endswith(" is the random seed"), peek()
    log["seed"] = int(line().split()[0])
    assert peek().endswith(" seconds per run")
    log["time_limit"] = float(line().split()[0])
    assert peek().endswith(" MB per run")
    log["memory_limit"] = float(line().split()[0])
    if peek().endswith(" runs per planner"):
        log["runs_per_planner"] = int(line().split()[0])
    assert peek().endswith(" seconds spent to collect the data")
    log["total_time"] = float(line().split()[0])
    if peek().endswith(" enum type"):
        for _ in range(int(float(line().split()[0]))):
            line()
    assert peek().endswith(" planners"), peek()
    planners = {}
    for _ in range(int(line().split()[0])):
        name = line()
        assert name and " " not in name, name
        common = {}
        assert peek().endswith(" common properties")
        for _ in range(int(line().split()[0])):
            key, value = line().split(" = ", 1)
            common[key] = value
        assert peek().endswith(" properties for each run")
        properties = []
        for _ in range(int(line().split()[0])):
            prop, kind = line().rsplit(" ", 1)
            assert kind in ("BOOLEAN", "INTEGER", "REAL"), kind
            properties.append((prop, kind))
        assert peek().endswith(" runs")
        runs = []
        for _ in range(int(line().split()[0])):
            fields = line().split("; ")
            assert fields[-1] == "", fields  # every value ends with "; "
            values = fields[:-1]
            assert len(values) == len(properties), (values, properties)
            run = {}
            for (prop, kind), text in zip(properties, values):
                run[prop] = float(text) if text not in ("", "nan", "inf", "-inf") else float(text or "nan")
                if kind in ("INTEGER", "BOOLEAN") and math.isfinite(run[prop]):
                    assert float(text) == int(float(text)), (prop, text)
            runs.append(run)
        assert line() == ".", path
        planners[name] = runs
    log["planners"] = planners
    return log


def main():
    rows = list(csv.DictReader(open(sys.argv[1], newline="", encoding="utf-8")))
    logs = [read_log(p) for p in sys.argv[2:]]
    kept = [r for r in rows if r["status"] != "interrupted"]
    assert sorted(log["experiment"] for log in logs) == sorted({r["scenario"] for r in kept})
    checked = 0
    for log in logs:
        scenario_rows = [r for r in kept if r["scenario"] == log["experiment"]]
        assert sum(len(runs) for runs in log["planners"].values()) == len(scenario_rows), log["experiment"]
        for name, runs in log["planners"].items():
            for run in runs:
                same = [r for r in scenario_rows if int(r["seed"]) == int(run["seed"]) and
                        ("-" + r["strategy"] in name or r["strategy"] in ("", "default"))]
                assert len(same) == 1, (log["experiment"], name, run["seed"])
                r = same[0]
                assert run["time"] == float(r["planning_time_s"]), (run["time"], r["planning_time_s"])
                assert run["solved"] == (1.0 if r["status"] == "solved" else 0.0)
                want = float(r["execution_time_s"] or "nan")
                assert (math.isnan(want) and math.isnan(run["execution time"])) or run["execution time"] == want
                checked += 1
    print(f"check_ompl_log: {len(logs)} logs, {checked} runs agree with summary.csv")


if __name__ == "__main__":
    main()
