"""Reading and plotting dcgplan results: summary.csv of a sweep (scripts/bench.sh) and HDF5 result
files (layout: docs/result-format.md).

Used by scripts/report.py and scripts/plot_result.py; importable on its own (numpy, h5py and
matplotlib from Debian's python3-numpy, python3-h5py, python3-matplotlib).
"""

import csv
import json
import math
import os
import re
import statistics
import time

import matplotlib

matplotlib.use("Agg")  # headless: PNG files only
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# summary.csv columns read as numbers (the others stay strings).
NUMERIC_COLUMNS = {
    "seed", "threads", "planning_time_s", "execution_time_s", "first_solution_time_s",
    "iterations", "tree_nodes", "controllers_simulated", "control_steps", "qp_solves",
    "qp_time_s", "distance_queries", "plan_controllers", "exit_code",
    "first_execution_time_s", "route_bound_s", "max_torque_ratio",
}


# ---------------------------------------------------------------------------------------------
# summary.csv and the table


def parse_number(text):
    """A CSV field as float; empty, "nan", "NaN" and anything unparsable are NaN."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_summary(path):
    """The rows of a summary.csv as dicts; numeric columns as floats (NaN when empty)."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        for key in NUMERIC_COLUMNS & row.keys():
            row[key] = parse_number(row[key])
        row.setdefault("strategy", "default")
        row["strategy"] = row["strategy"] or "default"
        row.setdefault("planner", "dcg")  # sweeps before the planners axis ran dcg
        row["planner"] = row["planner"] or "dcg"
    return rows


def natural_key(text):
    """Sort key that orders benchmark2 before benchmark10."""
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", str(text))]


def group_key(row):
    return (row["scenario"], row["planner"], row["strategy"], row["threads"])


def sort_key(key):
    scenario, planner, strategy, threads = key
    # dcg first, then the other planners by name
    return (natural_key(scenario), planner != "dcg", natural_key(planner), natural_key(strategy), threads)


def variant(g):
    """What distinguishes a group within its benchmark: the planner (unless dcg) and the strategy
    (unless the default), e.g. "ompl-rrt", "uniform", "dcg"."""
    parts = [g["planner"]] if g["planner"] != "dcg" else []
    if g["strategy"] != "default":
        parts.append(g["strategy"])
    return " ".join(parts) or "dcg"


def summarize(values):
    """mean, standard error of the mean, median of a list of numbers (None where undefined)."""
    if not values:
        return None, None, None
    mean = statistics.fmean(values)
    sem = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else None
    return mean, sem, statistics.median(values)


def table_groups(rows):
    """Per (scenario, planner, strategy, threads), in table order: a dict with n, solved, and
    planning/execution time statistics over the solved runs. Interrupted runs are left out."""
    groups = {}
    for row in rows:
        if row["status"] == "interrupted":
            continue  # did not run its course: neither a success nor a failure
        groups.setdefault(group_key(row), []).append(row)
    out = []
    for key in sorted(groups, key=sort_key):
        members = groups[key]
        solved = [r for r in members if r["status"] == "solved"]
        out.append({
            "scenario": key[0], "planner": key[1], "strategy": key[2], "threads": key[3],
            "n": len(members), "solved": len(solved),
            "planning": summarize([r["planning_time_s"] for r in solved]),
            "execution": summarize([r["execution_time_s"] for r in solved]),
            "rows": members,
        })
    return out


def fmt_mean_sem(stats):
    mean, sem, _ = stats
    if mean is None:
        return "–"
    return f"{mean:.2f} [{sem:.2f}]" if sem is not None else f"{mean:.2f} [–]"


def fmt_median(stats):
    return "–" if stats[2] is None else f"{stats[2]:.2f}"


def markdown_table(groups):
    """The paper's layout as a Markdown table: a row per benchmark (and planner / strategy /
    thread count when the sweep varies them)."""
    planners = {g["planner"] for g in groups}
    show_planner = len(planners) > 1 or planners - {"dcg"}
    strategies = {g["strategy"] for g in groups}
    threads = {g["threads"] for g in groups}
    show_strategy = len(strategies) > 1 or strategies - {"default"}
    show_threads = len(threads) > 1
    head = ["benchmark"]
    if show_planner:
        head.append("planner")
    if show_strategy:
        head.append("strategy")
    if show_threads:
        head.append("threads")
    head += ["planning time [s]", "median", "execution time [s]", "median", "success", "n"]
    lines = ["| " + " | ".join(head) + " |",
             "|" + "|".join(["---"] * (len(head) - 6) + ["--:"] * 6) + "|"]
    for g in groups:
        cells = [g["scenario"]]
        if show_planner:
            cells.append(g["planner"])
        if show_strategy:
            cells.append(g["strategy"])
        if show_threads:
            cells.append(f"{g['threads']:g}")
        rate = 100.0 * g["solved"] / g["n"]
        cells += [fmt_mean_sem(g["planning"]), fmt_median(g["planning"]),
                  fmt_mean_sem(g["execution"]), fmt_median(g["execution"]),
                  f"{rate:.0f} % ({g['solved']}/{g['n']})", str(g["n"])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def bound_table(groups):
    """Medians over the solved runs of the first plan's and the reported plan's execution time,
    the route bound (the plan's contacts made at the joints' limits, `dcgplan info`) and the
    plan's time over its bound; None when the sweep's summary has no route_bound_s column
    (results of dcgplan 0.1)."""
    if not any("route_bound_s" in r for g in groups for r in g["rows"]):
        return None
    head = ["benchmark", "first plan [s]", "plan [s]", "route bound [s]", "plan / bound", "solved"]
    lines = ["| " + " | ".join(head) + " |", "|---|" + "--:|" * (len(head) - 1)]
    for g in groups:
        solved = [r for r in g["rows"] if r["status"] == "solved"]
        def median_of(values, digits=2):
            values = [v for v in values if not math.isnan(v)]
            return f"{statistics.median(values):.{digits}f}" if values else "–"
        cells = [" ".join([g["scenario"]] + ([variant(g)] if variant(g) != "dcg" else []))]
        cells += [median_of([r.get("first_execution_time_s", math.nan) for r in solved]),
                  median_of([r["execution_time_s"] for r in solved]),
                  median_of([r.get("route_bound_s", math.nan) for r in solved]),
                  median_of([r["execution_time_s"] / r.get("route_bound_s", math.nan) for r in solved
                             if r.get("route_bound_s", 0) > 0])]
        cells.append(f"{len(solved)}/{g['n']}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def job_reports(rows, run_folder, kind):
    """(row, report) for each row whose job has a JOB.<kind>.json (bench.sh --execute: "execute",
    --simulate: "simulate") in the run folder, the JSON read."""
    for row in rows:
        path = os.path.join(run_folder, f"{row['job']}.{kind}.json")
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                yield row, json.load(f)


def execution_table(rows, run_folder):
    """Markdown table of the executions of a sweep run with bench.sh --execute: per scenario (and
    planner, strategy, mode, perturbation), the plans executed, the trials, how many succeeded and
    why the others failed, from the JOB.execute.json files. "" when there are none."""
    groups = {}
    for row, e in job_reports(rows, run_folder, "execute"):
        key = (row["scenario"], row["planner"], row["strategy"], e["mode"] + (" + replan" if e["replan"] else ""), e["perturb"])
        g = groups.setdefault(key, {"plans": 0, "trials": 0, "succeeded": 0, "failures": {}, "medians": []})
        g["plans"] += 1
        g["trials"] += e["trials"]
        g["succeeded"] += e["succeeded"]
        for cause, count in e["failures"].items():
            g["failures"][cause] = g["failures"].get(cause, 0) + count
        if e["execution_time_s"]["median"] is not None:
            g["medians"].append(e["execution_time_s"]["median"])
    if not groups:
        return ""
    lines = ["| scenario | planner | strategy | mode | perturbation | plans | trials | success | failures | execution time (median of plans' medians) |",
             "|---|---|---|---|---|---:|---:|---:|---|---:|"]
    for key in sorted(groups, key=lambda k: (natural_key(k[0]),) + k[1:]):
        g = groups[key]
        failures = ", ".join(f"{c} {n}" for c, n in sorted(g["failures"].items(), key=lambda x: -x[1])) or "none"
        rate = 100.0 * g["succeeded"] / g["trials"] if g["trials"] else float("nan")
        median = f"{statistics.median(g['medians']):.2f} s" if g["medians"] else "n/a"
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {key[3]} | {key[4]} | {g['plans']} | {g['trials']} | "
                     f"{rate:.1f} % | {failures} | {median} |")
    return "\n".join(lines)


def result_path(row, run_folder):
    """The result file of a summary row; when the run folder was moved, the file next to
    summary.csv with the same name."""
    path = row.get("file", "")
    if path and os.path.isfile(path):
        return path
    for candidate in (os.path.join(run_folder, os.path.basename(path)) if path else None,
                      os.path.join(run_folder, row.get("job", "") + ".h5")):
        if candidate and os.path.isfile(candidate):
            return candidate
    return None


# ---------------------------------------------------------------------------------------------
# result files


def _strings(values):
    return [v.decode("utf-8") if isinstance(v, bytes) else str(v) for v in values]


def _attr_str(attrs, key, default=""):
    v = attrs.get(key, default)
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)


def load_result(path):
    """The parts of a result file the plots use, as plain numpy arrays and lists."""
    with h5py.File(path, "r") as f:
        traj = f["trajectory"]
        res = {
            "path": path,
            "scenario": _attr_str(f.attrs, "scenario_name"),
            "seed": int(f.attrs.get("seed", 0)),
            "status": _attr_str(f["result"].attrs, "status"),
            "execution_time_s": float(f["result"].attrs.get("execution_time_s", math.nan)),
            "planning_time_s": float(f["result"].attrs.get("planning_time_s", math.nan)),
            "joint_names": _strings(traj.attrs.get("joint_names", [])),
            "t": traj["t"][()],
            "q": traj["q"][()],
            "object_pose": traj["object_pose"][()],
            "mode": traj["mode"][()],
            "mode_names": _strings(f["modes/name"][()]),
            "object_size": np.asarray(f["world/object"].attrs.get("size", [0, 0, 0])),
            "plan": {k: f["plan"][k][()] for k in ("t_start", "t_end", "from_mode", "to_mode")},
            "plan_kind": _strings(f["plan/kind"][()]),
            "progress": {k: f["progress"][k][()]
                         for k in ("t_wall", "tree_nodes", "best_execution_time")},
        }
        surfaces = {}
        if "world/surfaces" in f:
            for name, g in f["world/surfaces"].items():
                surfaces[name] = float(np.asarray(g.attrs.get("pose", [0, 0, 0]))[2])
        res["surface_heights"] = surfaces
    if not res["joint_names"]:
        res["joint_names"] = [f"q{i}" for i in range(res["q"].shape[1] if res["q"].ndim == 2 else 0)]
    return res


def load_progress(path):
    with h5py.File(path, "r") as f:
        return {k: f["progress"][k][()] for k in ("t_wall", "tree_nodes", "best_execution_time")}


def mode_segments(t, mode):
    """[(t_begin, t_end, mode index)] of the constant-mode stretches of a trajectory."""
    segments = []
    if len(t) == 0:
        return segments
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or mode[i] != mode[start]:
            end_t = t[i] if i < len(t) else t[-1]
            segments.append((float(t[start]), float(end_t), int(mode[start])))
            start = i
    return segments


def _title(res):
    return (f"{res['scenario']}, seed {res['seed']}: {res['status']}, execution "
            f"{res['execution_time_s']:.2f} s, planned in {res['planning_time_s']:.2f} s")


def _mode_changes(ax, res):
    for t0, _, _ in mode_segments(res["t"], res["mode"])[1:]:
        ax.axvline(t0, color="0.6", linestyle=":", linewidth=0.8)


def plot_joints(res, path):
    """Joint positions over time, one panel per robot."""
    robots = []
    for i, name in enumerate(res["joint_names"]):
        robot = name.split("/", 1)[0] if "/" in name else ""
        if not robots or robots[-1][0] != robot:
            robots.append((robot, []))
        robots[-1][1].append(i)
    fig, axes = plt.subplots(len(robots), 1, sharex=True, squeeze=False,
                             figsize=(9, 2.6 * len(robots) + 0.6))
    for ax, (robot, cols) in zip(axes[:, 0], robots):
        for c in cols:
            label = res["joint_names"][c].split("/", 1)[-1]
            ax.plot(res["t"], res["q"][:, c], label=label, linewidth=1.2)
        _mode_changes(ax, res)
        ax.set_ylabel(f"{robot} q [rad]" if robot else "q [rad]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)
    axes[-1, 0].set_xlabel("t [s] (dotted: mode changes)")
    axes[0, 0].set_title(_title(res), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_cube_height(res, path):
    """Height of the cube's centre over time, with the resting heights on the surfaces."""
    fig, ax = plt.subplots(figsize=(9, 3.2))
    z = res["object_pose"][:, 2] if len(res["t"]) else np.array([])
    ax.plot(res["t"], z, color="tab:blue", linewidth=1.5, label="cube centre z")
    half = float(res["object_size"][2]) / 2 if len(res["object_size"]) == 3 else 0.0
    by_height = {}
    for name, height in sorted(res["surface_heights"].items()):
        by_height.setdefault(round(height, 6), []).append(name)
    for k, (height, names) in enumerate(sorted(by_height.items())):
        ax.axhline(height + half, color=f"C{k + 1}", linestyle="--", linewidth=0.8,
                   label="resting on " + ", ".join(names))
    names = res["mode_names"]
    for t0, t1, m in mode_segments(res["t"], res["mode"]):
        name = names[m] if 0 <= m < len(names) else str(m)
        held = not any(name.startswith(s + ":") for s in res["surface_heights"])
        if held:
            ax.axvspan(t0, t1, color="tab:orange", alpha=0.12, linewidth=0)
    _mode_changes(ax, res)
    ax.set_xlabel("t [s] (shaded: cube held by a gripper)")
    ax.set_ylabel("z [m]")
    ax.set_title(_title(res), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_mode_timeline(res, path):
    """Which mode the system is in over time, and the plan's controllers below it."""
    segments = mode_segments(res["t"], res["mode"])
    names = res["mode_names"]
    visited = []
    for _, _, m in segments:
        if m not in visited:
            visited.append(m)
    rows = len(visited) + 1
    fig, ax = plt.subplots(figsize=(9, 0.45 * rows + 1.4))
    for t0, t1, m in segments:
        y = rows - 1 - visited.index(m)
        ax.broken_barh([(t0, max(t1 - t0, 1e-9))], (y - 0.35, 0.7), color=f"C{visited.index(m) % 10}")
    plan = res["plan"]
    for k, (t0, t1) in enumerate(zip(plan["t_start"], plan["t_end"])):
        kind = res["plan_kind"][k] if k < len(res["plan_kind"]) else ""
        color = "0.55" if kind == "random" else "black"
        ax.broken_barh([(float(t0), float(t1 - t0))], (-0.3, 0.6), color=color,
                       edgecolor="white", linewidth=0.8)
    labels = ["plan: random (grey) / transition (black)"]
    labels += [names[m] if 0 <= m < len(names) else str(m) for m in reversed(visited)]
    ax.set_yticks(range(rows))
    ax.set_yticklabels(labels, fontsize=8)
    ax.set_ylim(-0.6, rows - 0.4)
    ax.set_xlabel("t [s]")
    ax.set_title(_title(res), fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_result_file(path, out_dir, prefix=None):
    """The per-result plots of one result file. Returns the PNG paths, or raises ValueError when
    the file holds no trajectory (no solution)."""
    res = load_result(path)
    if len(res["t"]) == 0:
        raise ValueError(f"{path}: no trajectory (status {res['status']}): nothing to plot")
    if prefix is None:
        prefix = os.path.splitext(os.path.basename(path))[0]
    os.makedirs(out_dir, exist_ok=True)
    outputs = []
    for suffix, fn in (("joints", plot_joints), ("cube_height", plot_cube_height),
                       ("modes", plot_mode_timeline)):
        out = os.path.join(out_dir, f"{prefix}-{suffix}.png")
        fn(res, out)
        outputs.append(out)
    return outputs


# ---------------------------------------------------------------------------------------------
# sweep plots


def _group_label(g, show_strategy, show_threads):
    parts = [g["scenario"]]
    if show_strategy:
        parts.append(variant(g))
    if show_threads:
        parts.append(f"{g['threads']:g} thr")
    return "\n".join(parts)


def plot_planning_times(groups, path):
    """Planning time distribution per benchmark and strategy: box plot of the solved runs,
    every run a dot (crosses: no solution within the limit, drawn at the time they ran)."""
    strategies = {variant(g) for g in groups}
    show_strategy = len(strategies) > 1 or bool(strategies - {"dcg"})
    show_threads = len({g["threads"] for g in groups}) > 1
    strategy_colors = {s: f"C{i}" for i, s in enumerate(sorted(strategies, key=natural_key))}
    fig, ax = plt.subplots(figsize=(max(5.0, 1.1 * len(groups) + 2), 4.2))
    rng = np.random.default_rng(0)
    for i, g in enumerate(groups):
        solved = [r["planning_time_s"] for r in g["rows"] if r["status"] == "solved"]
        failed = [r["planning_time_s"] for r in g["rows"] if r["status"] != "solved"]
        color = strategy_colors[variant(g)]
        if solved:
            ax.boxplot([solved], positions=[i], widths=0.5, showfliers=False,
                       medianprops={"color": color}, boxprops={"color": color},
                       whiskerprops={"color": color}, capprops={"color": color})
            ax.scatter(i + rng.uniform(-0.15, 0.15, len(solved)), solved, s=14, color=color,
                       alpha=0.8, zorder=3)
        if failed:
            ax.scatter(i + rng.uniform(-0.15, 0.15, len(failed)), failed, s=22, marker="x",
                       color="tab:red", zorder=3)
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([_group_label(g, show_strategy, show_threads) for g in groups], fontsize=8)
    ax.set_xlim(-0.6, len(groups) - 0.4)
    ax.set_ylim(bottom=0)
    ax.set_ylabel("planning time [s]")
    ax.set_title("Planning time per run\n(dots: solved; red crosses: no solution within the limit)",
                 fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    if show_strategy:
        for s, c in strategy_colors.items():
            ax.plot([], [], "o", color=c, label=s)
        ax.legend(fontsize=8, title="strategy", title_fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _benchmark_panels(groups):
    """A figure with one panel per benchmark (three to a row), the benchmarks in order, the
    groups' variants (planner / strategy) in order and a colour for each."""
    scenarios = sorted({g["scenario"] for g in groups}, key=natural_key)
    variants = sorted({variant(g) for g in groups}, key=natural_key)
    colors = {v: f"C{i}" for i, v in enumerate(variants)}
    cols = min(3, len(scenarios)) or 1
    nrows = max(1, math.ceil(len(scenarios) / cols))
    fig, axes = plt.subplots(nrows, cols, squeeze=False, figsize=(4.2 * cols, 3.2 * nrows))
    for ax in axes.flat[len(scenarios):]:
        ax.set_visible(False)
    return fig, axes, scenarios, variants, colors


def anytime_median(progresses, grid):
    """The median over runs of the best execution time at each time of `grid` (wall seconds): a
    run's best plan so far from its /progress samples, infinitely slow before its first; the
    median is infinite (not drawn) while more than half the runs have none."""
    values = []
    for p in progresses:
        t = np.asarray(p["t_wall"], dtype=float)
        best = np.asarray(p["best_execution_time"], dtype=float)
        best = np.where(np.isnan(best), np.inf, best)
        index = np.searchsorted(t, grid, side="right") - 1  # the last sample at or before each time
        values.append(np.where(index >= 0, best[np.clip(index, 0, None)], np.inf))
    return np.median(np.vstack(values), axis=0) if values else np.full(len(grid), np.inf)


def plot_anytime(groups, run_folder, path):
    """The anytime curve: the median (over seeds) best execution time against planning time, one
    panel per benchmark, a line per planner / strategy, from the /progress of every result."""
    fig, axes, scenarios, variants, colors = _benchmark_panels(groups)
    for g in groups:
        progresses = []
        for r in g["rows"]:
            file = result_path(r, run_folder)
            if file is not None:
                progresses.append(load_progress(file))
        if not progresses:
            continue
        end = max(float(p["t_wall"][-1]) for p in progresses if len(p["t_wall"]))
        grid = np.linspace(0.0, end, 400)
        median = anytime_median(progresses, grid)
        ax = axes.flat[scenarios.index(g["scenario"])]
        finite = np.isfinite(median)
        ax.step(grid[finite], median[finite], where="post", color=colors[variant(g)], label=variant(g))
    for ax, scenario in zip(axes.flat, scenarios):
        ax.set_title(scenario, fontsize=9)
        ax.set_xlabel("planning time [s]")
        ax.set_ylabel("median best execution time [s]")
        ax.grid(True, alpha=0.3)
    if len(variants) > 1:
        axes.flat[0].legend(fontsize=8)
    fig.suptitle("Anytime curve: median over seeds of the best plan's execution time", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_tree_growth(groups, run_folder, path):
    """Tree nodes over wall time from /progress, one panel per benchmark, a line per run
    (coloured by strategy); a dot where the run found its first solution."""
    fig, axes, scenarios, strategies, colors = _benchmark_panels(groups)
    for g in groups:
        ax = axes.flat[scenarios.index(g["scenario"])]
        for r in g["rows"]:
            file = result_path(r, run_folder)
            if file is None:
                continue
            p = load_progress(file)
            if len(p["t_wall"]) == 0:
                continue
            t = np.concatenate([[0.0], p["t_wall"]])
            n = np.concatenate([[1], p["tree_nodes"]])  # the root at t = 0
            ax.plot(t, n, color=colors[variant(g)], linewidth=1, alpha=0.8)
            finite = np.flatnonzero(np.isfinite(p["best_execution_time"]))
            if finite.size:
                k = finite[0]
                ax.plot(p["t_wall"][k], p["tree_nodes"][k], "o", color=colors[variant(g)],
                        markersize=4)
    for ax, s in zip(axes.flat, scenarios):
        ax.set_title(s, fontsize=10)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("tree nodes")
        ax.grid(True, alpha=0.3)
    if len(strategies) > 1 or strategies != ["dcg"]:
        for s in strategies:
            axes.flat[0].plot([], [], color=colors[s], label=s)
        axes.flat[0].legend(fontsize=8, title="strategy", title_fontsize=8)
    fig.suptitle("Search tree growth (dots: first solution)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# OMPL's benchmark log format

# The run properties written per run: (OMPL's property name, its type, the summary column).
OMPL_RUN_PROPERTIES = [
    ("time", "REAL", "planning_time_s"),
    ("solved", "BOOLEAN", "status"),
    ("seed", "INTEGER", "seed"),
    ("threads", "INTEGER", "threads"),
    ("first solution time", "REAL", "first_solution_time_s"),
    ("execution time", "REAL", "execution_time_s"),
    ("first plan execution time", "REAL", "first_execution_time_s"),
    ("route bound", "REAL", "route_bound_s"),
    ("iterations", "INTEGER", "iterations"),
    ("tree nodes", "INTEGER", "tree_nodes"),
    ("controllers simulated", "INTEGER", "controllers_simulated"),
    ("control steps", "INTEGER", "control_steps"),
]


def _ompl_value(row, column, kind):
    if column == "status":
        return "1" if row.get("status") == "solved" else "0"
    value = row.get(column)
    if value is None or value == "" or (isinstance(value, float) and math.isnan(value)):
        return "nan"
    number = float(value)
    if math.isinf(number):
        return "inf" if number > 0 else "-inf"
    return str(int(number)) if kind in ("INTEGER", "BOOLEAN") else repr(number)


def _ompl_planner_name(row):
    """dcg, ompl-est, ...; the preset and the strategy added when they are not the default."""
    parts = [row.get("planner") or "dcg"]
    for key in ("preset", "strategy"):
        if (row.get(key) or "default") != "default":
            parts.append(row[key])
    return "-".join(parts)


def ompl_benchmark_logs(rows, folder, sweep="dcgplan sweep"):
    """One log per scenario (FOLDER/SCENARIO.log) in OMPL's benchmark log format, the format
    ompl::tools::Benchmark writes and ompl_benchmark_statistics.py reads into Planner Arena's
    database: an experiment per scenario, a planner per planner / preset / strategy of the sweep,
    a run per row. Interrupted runs are left out. Returns the files written."""
    os.makedirs(folder, exist_ok=True)
    written = []
    by_scenario = {}
    for r in rows:
        if r.get("status") != "interrupted":
            by_scenario.setdefault(r["scenario"], []).append(r)
    for scenario in sorted(by_scenario, key=natural_key):
        runs = by_scenario[scenario]
        planners = {}
        for r in runs:
            planners.setdefault(_ompl_planner_name(r), []).append(r)
        limits = {float(m.group(1)) for r in runs for m in [re.search(r"time_limit=([0-9.eE+-]+)", r.get("settings") or "")] if m}
        time_limit = max(limits) if limits else 60.0
        speeds = sorted({int(parse_number(r.get("steps_per_s_before"))) for r in runs
                         if math.isfinite(parse_number(r.get("steps_per_s_before")))})
        versions = sorted({str(r.get("dcgplan_version") or "") for r in runs} - {""})
        commits = sorted({str(r.get("dcgplan_commit") or "") for r in runs} - {""})
        seeds = sorted(int(float(r["seed"])) for r in runs)
        total = sum(float(r["planning_time_s"]) for r in runs if not math.isnan(float(r["planning_time_s"])))
        lines = [
            f"dcgplan version {versions[0] if versions else 'unknown'}",
            f"Experiment {scenario}",
            f"Running on {sweep.replace(' ', '-')}",
            f"Starting at {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}",
            "<<<|",
            f"dcgplan {', '.join(versions) or 'unknown'} (commit {', '.join(commits) or 'unknown'}); scenario {scenario}; "
            f"seeds {seeds[0]}-{seeds[-1]}; settings: {', '.join(sorted({r.get('settings') or '-' for r in runs}))}",
            "|>>>",
            "<<<|",
            f"machine speed before the sweep: {', '.join(str(s) for s in speeds) or 'not measured'} control steps/s (bench_control)",
            "|>>>",
            f"{seeds[0]} is the random seed",
            f"{time_limit!r} seconds per run",
            "0.0 MB per run",
            f"{max(len(p) for p in planners.values())} runs per planner",
            f"{total!r} seconds spent to collect the data",
            f"{len(planners)} planners",
        ]
        for name, planner_runs in planners.items():
            lines += [name, "0 common properties", f"{len(OMPL_RUN_PROPERTIES)} properties for each run"]
            lines += [f"{prop} {kind}" for prop, kind, _ in OMPL_RUN_PROPERTIES]
            lines.append(f"{len(planner_runs)} runs")
            for r in sorted(planner_runs, key=lambda r: float(r["seed"])):
                lines.append("".join(f"{_ompl_value(r, column, kind)}; " for _, kind, column in OMPL_RUN_PROPERTIES))
            lines.append(".")
        path = os.path.join(folder, f"{scenario}.log")
        with open(path + ".tmp", "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(path + ".tmp", path)
        written.append(path)
    return written
