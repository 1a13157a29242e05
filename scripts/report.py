#!/usr/bin/python3
"""report.py RUN_FOLDER: the table of a benchmark sweep (scripts/bench.sh) in the paper's layout,
as Markdown on stdout, and PNG plots in the run folder.

Table, per benchmark (and strategy, and thread count when the sweep varies them): planning time
and execution time of the solved runs as mean [standard error of the mean] and median, the success
rate (runs that found a solution within the time limit) and the number of runs n.

Plots written into RUN_FOLDER:
  planning_time.png          planning-time distribution per benchmark and strategy
  tree_growth.png            search-tree nodes over wall time (/progress of every result)
  anytime.png                median best execution time over planning time, per benchmark (only
                             when some run optimised, --optimize)
  JOB-joints.png, JOB-cube_height.png, JOB-modes.png
                             one solved result: joint trajectories, the cube's height, modes
With bench.sh --execute, a second table gives the success rates of the plans executed in perturbed
worlds per scenario (JOB.execute.json); with bench.sh --simulate, another gives what physics
(MuJoCo, docs/simulate.md) made of the solved plans (JOB.simulate.json). The tables and links to
the plots are also written to RUN_FOLDER/report.md.

Uses /usr/bin/python3 (Debian's numpy, h5py, matplotlib); see docs/benchmarking.md.
"""

import argparse
import os
import statistics
import sys

import dcgplan_results as dr


def simulation_table(rows, run_folder):
    """Markdown table of the simulations of a sweep run with bench.sh --simulate: per scenario (and
    planner, strategy), the plans simulated, how many ended with the cube in the goal and how many
    passed every check, the largest and median torque ratio and tracking error, and the plans
    with contacts the plan keeps apart, from the JOB.simulate.json files. "" when there are none."""
    groups = {}
    for row, s in dr.job_reports(rows, run_folder, "simulate"):
        g = groups.setdefault((row["scenario"], row["planner"], row["strategy"]),
                              {"plans": 0, "goal": 0, "ok": 0, "torque": [], "tracking": [], "contacts": 0, "failures": {}})
        g["plans"] += 1
        g["goal"] += bool(s["goal_reached"])
        g["ok"] += not s["failures"]
        g["torque"].append(s["max_torque_ratio"])
        g["tracking"].append(s["max_tracking_error_m"])
        g["contacts"] += bool(s["contacts"])
        for f in s["failures"]:
            g["failures"][f] = g["failures"].get(f, 0) + 1
    if not groups:
        return ""
    lines = ["| scenario | planner | strategy | plans | cube in goal | all checks | torque ratio (median, max) | "
             "tracking error mm (median, max) | plans with contacts | failed checks |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for key in sorted(groups, key=lambda k: (dr.natural_key(k[0]),) + k[1:]):
        g = groups[key]
        failures = ", ".join(f"{c} {n}" for c, n in sorted(g["failures"].items(), key=lambda x: -x[1])) or "none"
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {g['plans']} | {g['goal']} | {g['ok']} | "
                     f"{statistics.median(g['torque']):.2f}, {max(g['torque']):.2f} | "
                     f"{1e3 * statistics.median(g['tracking']):.1f}, {1e3 * max(g['tracking']):.1f} | "
                     f"{g['contacts']} | {failures} |")
    return "\n".join(lines)


def pick_example(groups, run_folder, wanted):
    """The result file for the per-result plots: --example (a job name or a file), else the
    first solved run in table order."""
    if wanted:
        if os.path.isfile(wanted):
            return wanted
        candidate = os.path.join(run_folder, wanted if wanted.endswith(".h5") else wanted + ".h5")
        if os.path.isfile(candidate):
            return candidate
        raise SystemExit(f"report.py: error: --example {wanted}: no such job or file")
    for g in groups:
        for r in sorted(g["rows"], key=lambda r: r["seed"]):
            if r["status"] == "solved":
                path = dr.result_path(r, run_folder)
                if path:
                    return path
    return None


def main():
    parser = argparse.ArgumentParser(
        description="Table (Markdown, on stdout) and plots (PNG, into the run folder) of a "
                    "dcgplan benchmark sweep.")
    parser.add_argument("run_folder", help="run folder of scripts/bench.sh (with summary.csv)")
    parser.add_argument("--example", metavar="JOB|FILE",
                        help="result for the per-result plots (default: the first solved run)")
    parser.add_argument("--no-plots", action="store_true", help="only the table")
    parser.add_argument("--ompl-log", metavar="DIR",
                        help="also write the sweep in OMPL's benchmark log format, DIR/SCENARIO.log per scenario "
                             "(ompl_benchmark_statistics.py DIR/*.log -d sweep.db, then Planner Arena)")
    args = parser.parse_args()

    run = args.run_folder
    summary = os.path.join(run, "summary.csv")
    if not os.path.isfile(summary):
        print(f"report.py: error: no {summary} (collect it with scripts/bench.sh --collect {run})",
              file=sys.stderr)
        return 2
    rows = dr.read_summary(summary)
    groups = dr.table_groups(rows)
    table = dr.markdown_table(groups)
    versions = sorted({r.get("dcgplan_version", "") for r in rows} - {""})
    threads = sorted({r["threads"] for r in rows})
    note = (f"Planning and execution time in seconds over the solved runs: mean [standard error "
            f"of the mean] and median; success: runs that found a solution within the time "
            f"limit; n: runs. {len(rows)} runs")
    interrupted = sum(1 for r in rows if r["status"] == "interrupted")
    if interrupted:
        note += f" ({interrupted} interrupted left out: finish them with bench.sh --resume)"
    if len(threads) == 1:
        note += f", {threads[0]:g} thread{'s' if threads[0] != 1 else ''} per run"
    if versions:
        note += ", dcgplan " + ", ".join(versions)
    note += "."
    bounds = dr.bound_table(groups)
    if bounds:
        note += ("\n\nExecution times against the route bound, medians over the solved runs: the "
                 "earliest the plan's contacts (grasps, hand-overs, placements, in its configurations) "
                 "can be made with every joint at its velocity and acceleration limit, collisions "
                 "ignored (`dcgplan info`).\n\n" + bounds)
    executions = dr.execution_table(rows, run)
    if executions:
        note += ("\n\nExecutions of the solved plans in perturbed worlds (bench.sh --execute, "
                 "docs/execution.md): success is the share of trials whose trajectory reached the goal "
                 "and passes `dcgplan verify` in the true world.\n\n" + executions)
    simulations = simulation_table(rows, run)
    if simulations:
        note += ("\n\nThe solved plans in MuJoCo (bench.sh --simulate, docs/simulate.md): cube in goal is the "
                 "plans whose cube rests in the goal region after the plan and the settling time; all checks "
                 "adds torques within the effort limits, the tool within 10 mm of the plan, no contact deeper "
                 "than 1 mm between bodies the plan keeps apart, every grasp engaged and no slip on a belt.\n\n"
                 + simulations)
    print(table)
    print()
    print(note)
    if not rows:
        print("report.py: warning: summary.csv has no rows", file=sys.stderr)
        return 1

    if args.ompl_log:
        for path in dr.ompl_benchmark_logs(rows, args.ompl_log, sweep=os.path.basename(os.path.abspath(run))):
            print(f"report.py: wrote {path}", file=sys.stderr)

    plots = []
    if not args.no_plots:
        out = os.path.join(run, "planning_time.png")
        dr.plot_planning_times(groups, out)
        plots.append(out)
        out = os.path.join(run, "tree_growth.png")
        dr.plot_tree_growth(groups, run, out)
        plots.append(out)
        # The anytime curve only shows something when a run searched on after its first plan (rows
        # without the settings column, from older sweeps, cannot tell: drawn).
        out = os.path.join(run, "anytime.png")
        if any("settings" not in r or "optimize=" in (r["settings"] or "") for r in rows):
            dr.plot_anytime(groups, run, out)
            plots.append(out)
        else:
            if os.path.exists(out):
                os.remove(out)  # of an earlier report of this folder
            print("report.py: no run searched on after its first plan (--optimize): no anytime.png", file=sys.stderr)
        example = pick_example(groups, run, args.example)
        if example is None:
            print("report.py: no solved run: no per-result plots", file=sys.stderr)
        else:
            try:
                plots += dr.plot_result_file(example, run)
            except ValueError as e:
                print(f"report.py: {e}", file=sys.stderr)
        for p in plots:
            print(f"report.py: wrote {p}", file=sys.stderr)

    with open(os.path.join(run, "report.md.tmp"), "w", encoding="utf-8") as f:
        f.write(table + "\n\n" + note + "\n")
        for p in plots:
            name = os.path.basename(p)
            f.write(f"\n![{os.path.splitext(name)[0]}]({name})\n")
    os.replace(os.path.join(run, "report.md.tmp"), os.path.join(run, "report.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
