#!/usr/bin/python3
"""The tables of docs/performance.md, generated from the sweeps' rows in docs/performance/*.csv.

Every table of the page sits between two markers,

    <!-- perfdoc:NAME -->
    ...generated...
    <!-- /perfdoc:NAME -->

and this script writes what lies between them from the CSV files (bench.sh's summary.csv rows,
copied as they are, with their provenance columns). `scripts/perfdoc.py` rewrites the page;
`scripts/perfdoc.py --check` changes nothing and exits 1, naming the tables that differ, when the
page is not what its data give (the test scripts:perfdoc runs it). Only the standard library.

Statistics: mean ± standard error of the mean, and the median; planning times also in
thread-seconds (seconds × the run's threads). Tables of the dcg planner take the solved runs;
the paper presets' tables count a run without a solution as its time limit (300 s), as they say.
"""
import argparse
import csv
import math
import os
import re
import statistics
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_DOC = os.path.join(REPO, "docs", "performance.md")
MARKER = re.compile(r"<!-- perfdoc:([a-z0-9-]+) -->\n(.*?)<!-- /perfdoc:\1 -->", re.S)
PLANNER_ORDER = ["dcg", "ompl-est", "ompl-kpiece", "ompl-pdst", "ompl-rrt", "ompl-sst"]


# ---------------------------------------------------------------------------------------------
# rows and statistics


def read_rows(data, name):
    with open(os.path.join(data, name), newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def natural(text):
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", text)]


def by(rows, *keys):
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in keys), []).append(row)
    return {k: groups[k] for k in sorted(groups, key=lambda k: [natural(x) for x in k])}


def solved(rows):
    return [r for r in rows if r["status"] == "solved"]


def stats(values):
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return None
    sem = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else math.nan
    return statistics.fmean(values), sem, statistics.median(values)


def fmt(x, digits=None):
    if x is None or math.isnan(x):
        return "–"
    if digits is None:
        digits = digits_of(x)
    return f"{x:.{digits}f}"


def digits_of(x):
    return 3 if abs(x) < 1 else 2 if abs(x) < 10 else 1


def mean_sem(s, digits=None):
    """mean ± standard error, both to the mean's precision."""
    if s is None:
        return "–"
    digits = digits_of(s[0]) if digits is None else digits
    return f"{fmt(s[0], digits)} ± {fmt(s[1], digits)}"


def median(s, digits=None):
    return "–" if s is None else fmt(s[2], digits)


def planning(rows, limit=None):
    """Planning seconds of the solved runs, or of all with an unsolved run counted as `limit`."""
    if limit is None:
        return [number(r["planning_time_s"]) for r in solved(rows)]
    return [number(r["planning_time_s"]) if r["status"] == "solved" else limit for r in rows]


def thread_seconds(rows, limit=None):
    if limit is None:
        return [number(r["planning_time_s"]) * number(r["threads"]) for r in solved(rows)]
    return [(number(r["planning_time_s"]) if r["status"] == "solved" else limit) * number(r["threads"]) for r in rows]


def column(rows, key):
    return [number(r[key]) for r in rows]


def benchmark_number(scenario):
    return scenario.replace("benchmark", "")


def table(header, rows):
    align = ["---" if i == 0 else "--:" for i in range(len(header))]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# the tables


def provenance(data):
    """One row per CSV: what made its rows and how fast the machine was."""
    out = []
    for name in sorted(os.listdir(data)):
        if not name.endswith(".csv") or name == "paper-reported.csv":
            continue
        rows = read_rows(data, name)
        if not rows or "dcgplan_commit" not in rows[0]:
            continue
        distinct = lambda key: ", ".join(sorted({r[key] or "–" for r in rows}, key=natural))  # noqa: E731
        seeds = sorted(int(r["seed"]) for r in rows)
        speed = " / ".join(", ".join(f"{v:,.0f}" for v in sorted({number(r[k]) for r in rows if r[k]})) or "–"
                           for k in ("steps_per_s_before", "steps_per_s_after"))
        # The planner's own pace in each run: control steps per thread-second of planning (it varies with what
        # the runs simulate, and drops under load; comparable between sweeps of the same scenarios).
        pace = stats([number(r["control_steps"]) / (number(r["planning_time_s"]) * number(r["threads"]))
                      for r in rows if number(r["planning_time_s"]) > 0])
        out.append([f"[{name}](performance/{name})", len(rows), distinct("dcgplan_commit"), distinct("preset"),
                    distinct("settings").replace("time_limit=", "time limit ").replace("optimize=", "optimize "),
                    distinct("planner"), distinct("threads"), f"{seeds[0]}–{seeds[-1]}", speed,
                    f"{pace[2]:,.0f}" if pace else "–"])
    return table(["rows", "runs", "commit", "preset", "settings (besides the preset's)", "planner", "threads", "seeds",
                  "machine before / after [control steps/s]", "runs' pace, median [control steps per thread-s]"], out)


def beside_previous(data, name):
    """This version against the previous one, run after run on the same seeds (one thread)."""
    out = []
    for (scenario,), rows in by(read_rows(data, name), "scenario").items():
        pairs = by(rows, "seed")
        previous = {seed: next(r for r in rs if r["version"] == "previous") for (seed,), rs in pairs.items()}
        this = {seed: next(r for r in rs if r["version"] == "this") for (seed,), rs in pairs.items()}
        same = sum(previous[s]["execution_time_s"] == this[s]["execution_time_s"] and
                   previous[s]["tree_nodes"] == this[s]["tree_nodes"] for s in previous)
        ratios = [number(this[s]["planning_time_s"]) / number(previous[s]["planning_time_s"]) for s in previous]
        out.append([benchmark_number(scenario), f"{same}/{len(pairs)}",
                    median(stats([number(r["planning_time_s"]) for r in previous.values()])),
                    median(stats([number(r["planning_time_s"]) for r in this.values()])), median(stats(ratios), 2),
                    median(stats([number(r["execution_time_s"]) for r in previous.values()])),
                    median(stats([number(r["execution_time_s"]) for r in this.values()]))])
    return table(["benchmark", "the same plan (execution time and tree)", "planning, previous, median [s]", "this [s]",
                  "this / previous, median of the runs", "execution, previous, median [s]", "this [s]"], out)


def dcg_table(data, name):
    """Planning and execution per benchmark, the solved runs."""
    out = []
    for (scenario,), rows in by(read_rows(data, name), "scenario").items():
        ok = solved(rows)
        ratio = [e / b for e, b in zip(column(ok, "execution_time_s"), column(ok, "route_bound_s")) if b > 0]
        p, ts = stats(planning(rows)), stats(thread_seconds(rows))
        out.append([benchmark_number(scenario), f"{len(ok)}/{len(rows)}", mean_sem(p), median(p), mean_sem(ts),
                    median(stats(column(ok, "first_solution_time_s"))), median(stats(column(ok, "first_execution_time_s"))),
                    mean_sem(stats(column(ok, "execution_time_s"))), median(stats(column(ok, "execution_time_s"))),
                    median(stats(column(ok, "route_bound_s"))), median(stats(ratio))])
    return table(["benchmark", "solved", "planning [s]", "median", "[thread-s]", "first plan found, median [s]",
                  "its execution, median [s]", "execution [s]", "median", "route bound, median [s]",
                  "execution / bound, median"], out)


def paper_reported(data):
    return {r["benchmark"]: r for r in read_rows(data, "paper-reported.csv")}


def paper_table(data, name, limit):
    """The paper preset against the paper's means, in thread-seconds (ours: seconds × threads)."""
    reported = paper_reported(data)
    out = []
    for (scenario,), rows in by(read_rows(data, name), "scenario").items():
        b = benchmark_number(scenario)
        paper_ts = number(reported[b]["planning_mean_s"]) * number(reported[b]["cores"])
        ts = stats(thread_seconds(rows, limit))
        p = stats(planning(rows, limit))
        out.append([b, fmt(paper_ts, 0), f"{len(solved(rows))}/{len(rows)}", mean_sem(p), median(p), mean_sem(ts, 0),
                    "yes" if ts[0] <= paper_ts else "no", mean_sem(stats(column(solved(rows), "execution_time_s"))),
                    reported[b]["execution_mean_s"]])
    return table(["benchmark", "paper [thread-s]", "solved", "planning [s]", "median", "[thread-s]",
                  "mean ≤ paper's?", "execution [s]", "paper's execution [s]"], out)


def paper_claim(data, name, limit):
    """The sentence that states what the fresh seeds give for the paper preset."""
    reported = paper_reported(data)
    met, longer, cells, close = 0, 0, [], []
    for (scenario,), rows in by(read_rows(data, name), "scenario").items():
        b = benchmark_number(scenario)
        paper_ts = number(reported[b]["planning_mean_s"]) * number(reported[b]["cores"])
        mean_ts, sem_ts, _ = stats(thread_seconds(rows, limit))
        met += mean_ts <= paper_ts
        cells.append(f"{fmt(mean_ts, 0)} against {fmt(paper_ts, 0)}")
        longer += stats(column(solved(rows), "execution_time_s"))[0] > number(reported[b]["execution_mean_s"])
        if abs(paper_ts - mean_ts) < 2 * sem_ts:
            close.append(f"benchmark {b} ({fmt(mean_ts, 0)} ± {fmt(sem_ts, 0)} against {fmt(paper_ts, 0)})")
    rows = read_rows(data, name)
    text = (f"On these seeds `--paper` solves {len(solved(rows))} of {len(rows)} runs, and its mean planning time in "
            f"thread-seconds is at most the paper's on {met} of {len(cells)} benchmarks ({'; '.join(cells)}, "
            f"benchmarks 1–{len(cells)}).")
    if close:
        text += (f" The difference is less than two standard errors on {', '.join(close)}: there another set of seeds "
                 f"may land on either side.")
    text += (f" Its plans take longer to execute than the paper's on {longer} of {len(cells)} benchmarks (mean "
             f"execution above the paper's mean): every random motion of the path is kept, and uniform targets send the "
             f"arms far about (the slides do not say how the paper's targets are drawn).")
    return text + "\n"


def default_against_paper(data, default_name, paper_name, limit):
    """How much less our defaults plan than the paper preset, in mean thread-seconds, same seeds."""
    ours, theirs = by(read_rows(data, default_name), "scenario"), by(read_rows(data, paper_name), "scenario")
    cells = []
    for (scenario,), rows in ours.items():
        seeds = {r["seed"] for r in rows}
        paper_rows = [r for r in theirs.get((scenario,), []) if r["seed"] in seeds]
        cells.append((stats(thread_seconds(rows, limit))[0], stats(thread_seconds(paper_rows, limit))[0]))
    ratios = [p / d for d, p in cells]
    return (f"Our defaults on the same seeds plan in a mean of {' / '.join(fmt(d) for d, _ in cells)} thread-seconds "
            f"(benchmarks 1–{len(cells)}, the shortening included), {fmt(min(ratios), 0)}–{fmt(max(ratios), 0)} times "
            f"less than `--paper`.\n")


def strict_table(data, strict_name, paper_name, limit):
    """--paper-strict against --paper on the seeds both ran."""
    strict = by(read_rows(data, strict_name), "scenario")
    paper = by(read_rows(data, paper_name), "scenario")
    out = []
    for (scenario,), rows in strict.items():
        seeds = {r["seed"] for r in rows}
        same = [r for r in paper.get((scenario,), []) if r["seed"] in seeds]
        s, p = stats(planning(rows, limit)), stats(planning(same, limit))
        ratio = s[0] / p[0] if p and p[0] > 0 else math.nan
        steps = lambda rs: stats([number(r["control_steps"]) / number(r["iterations"]) for r in rs if number(r["iterations"]) > 0])  # noqa: E731
        out.append([benchmark_number(scenario), f"{len(solved(rows))}/{len(rows)}", mean_sem(s), median(s),
                    f"{len(solved(same))}/{len(same)}", mean_sem(p), median(p), fmt(ratio, 1),
                    median(steps(rows), 0), median(steps(same), 0)])
    return table(["benchmark", "strict: solved", "planning [s]", "median", "`--paper`: solved", "planning [s]", "median",
                  "ratio of the means", "strict: steps per iteration, median", "`--paper`"], out)


def strict_claim(data, strict_name, paper_name, limit):
    """What the strict preset costs against --paper on the same seeds, in a sentence."""
    strict, paper = read_rows(data, strict_name), by(read_rows(data, paper_name), "scenario")
    unsolved = [f"benchmark {benchmark_number(r['scenario'])} seed {r['seed']}" for r in strict if r["status"] != "solved"]
    ratios = []
    for (scenario,), rows in by(strict, "scenario").items():
        seeds = {r["seed"] for r in rows}
        same = [r for r in paper.get((scenario,), []) if r["seed"] in seeds]
        ratios.append(stats(planning(rows, limit))[0] / stats(planning(same, limit))[0])
    text = f"`--paper-strict` solves {len(solved(strict))} of {len(strict)} runs"
    if unsolved:
        text += f" (not within {fmt(limit, 0)} s: {', '.join(unsolved)}, counted as {fmt(limit, 0)} s)"
    text += (f", and its mean planning time is {' / '.join(fmt(r, 1) for r in ratios)} times that of `--paper` on the same "
             f"seeds (benchmarks 1–{len(ratios)}): the fail-fast rules and the pairs left without a barrier are much "
             f"of what makes the paper preset's numbers. The next table tells the two apart.")
    return text + "\n"


def departures_table(data, name, limit):
    """`--paper` and `--paper` with one switch set the other way (scripts/departures.sh), on the same seeds."""
    variants = {}
    for row in read_rows(data, name):
        variants.setdefault(row["variant"], []).append(row)
    base = stats(planning(variants["paper"], limit))[0]
    out = []
    for variant, rows in variants.items():  # in the script's order
        p = stats(planning(rows, limit))
        out.append([f"`{variant}`", f"{len(solved(rows))}/{len(rows)}", mean_sem(p), median(p), fmt(p[0] / base, 2),
                    median(stats(column(solved(rows), "execution_time_s")))])
    return table(["variant (`--paper` and)", "solved", "planning [s]", "median", "mean / `--paper`'s",
                  "execution, median [s]"], out)


def departures_claim(data, name, limit):
    """Which switches change --paper's planning time by more than the noise: paired by scenario and
    seed, the mean difference against two standard errors of it."""
    variants = {}
    for row in read_rows(data, name):
        variants.setdefault(row["variant"], {})[(row["scenario"], row["seed"])] = row
    base = variants["paper"]
    slower, faster, within = [], [], []
    for variant, rows in variants.items():
        if variant == "paper":
            continue
        pairs = [(planning([rows[k]], limit)[0], planning([base[k]], limit)[0]) for k in rows if k in base]
        diff = stats([v - b for v, b in pairs])
        ratio = stats([v for v, _ in pairs])[0] / stats([b for _, b in pairs])[0]
        cell = f"`{variant}` ({fmt(ratio, 2)} times)"
        if diff and diff[1] > 0 and abs(diff[0]) > 2 * diff[1]:
            (slower if diff[0] > 0 else faster).append(cell)
        else:
            within.append(f"`{variant}`")
    text = (f"Paired by benchmark and seed, the switches that change `--paper`'s mean planning time by more than two "
            f"standard errors of the difference: slower with {', '.join(slower) or 'none'}; faster with "
            f"{', '.join(faster) or 'none'}. Within the noise of {len(base)} runs: {', '.join(within) or 'none'}.")
    return text + "\n"


def ompl_table(data, name):
    """Every planner with dcgplan's controllers, one thread, the solved runs."""
    out = []
    groups = by(read_rows(data, name), "scenario", "planner")
    keys = sorted(groups, key=lambda k: (natural(k[0]), PLANNER_ORDER.index(k[1]) if k[1] in PLANNER_ORDER else 99))
    for scenario, planner in keys:
        rows = groups[(scenario, planner)]
        ok = solved(rows)
        p, e = stats(planning(rows)), stats(column(ok, "execution_time_s"))
        label = f"**{planner}**" if planner == "dcg" else planner
        out.append([benchmark_number(scenario), label, f"{len(ok)}/{len(rows)}", median(stats(column(ok, "first_solution_time_s"))),
                    mean_sem(p), median(p), mean_sem(e), median(e)])
    return table(["benchmark", "planner", "solved", "first plan, median [s]", "planning [s] (= thread-s)", "median",
                  "execution [s]", "median"], out)


def ompl_claim(data, name):
    """On how many benchmarks dcg's medians are below every other planner's."""
    groups = by(read_rows(data, name), "scenario", "planner")
    scenarios = sorted({k[0] for k in groups}, key=natural)
    wins = {"first": [], "planning": [], "execution": []}
    for scenario in scenarios:
        medians = {}
        for (sc, planner), rows in groups.items():
            if sc != scenario or not solved(rows):
                continue
            ok = solved(rows)
            medians[planner] = {"first": statistics.median(column(ok, "first_solution_time_s")),
                                "planning": statistics.median(planning(rows)),
                                "execution": statistics.median(column(ok, "execution_time_s"))}
        for what in wins:
            if "dcg" in medians and all(medians["dcg"][what] < m[what] for p, m in medians.items() if p != "dcg"):
                wins[what].append(benchmark_number(scenario))
    said = lambda w: f"{len(w)} of {len(scenarios)}" + (f" (benchmarks {', '.join(w)})" if w else "")  # noqa: E731
    return (f"dcg's median time to its first plan is below every OMPL planner's on {said(wins['first'])}, its median "
            f"planning time (the first plan and its shortening) on {said(wins['planning'])}, and its median execution "
            f"time on {said(wins['execution'])}.\n")


def sst_claim(data, name):
    """How often SST's plan is RRT's: the same execution time and iterations for a seed."""
    runs = by(read_rows(data, name), "scenario", "seed", "planner")
    pairs = [(runs[k], runs.get((k[0], k[1], "ompl-sst"))) for k in runs if k[2] == "ompl-rrt"]
    pairs = [(a[0], b[0]) for a, b in pairs if b and a[0]["status"] == b[0]["status"] == "solved"]
    same = sum(a["execution_time_s"] == b["execution_time_s"] and a["iterations"] == b["iterations"] for a, b in pairs)
    fewer = sum(number(b["tree_nodes"]) < number(a["tree_nodes"]) for a, b in pairs)
    return (f"In {same} of the {len(pairs)} runs both solved, SST's plan is RRT's (the same execution time after the "
            f"same number of iterations), and in {fewer} its tree is smaller.\n")


def generality_table(data, name):
    out = []
    for (scenario,), rows in by(read_rows(data, name), "scenario").items():
        ok = solved(rows)
        p = stats(planning(rows))
        out.append([scenario, f"{len(ok)}/{len(rows)}", median(p), median(stats(thread_seconds(rows))),
                    fmt(max(planning(rows), default=math.nan)), median(stats(column(ok, "execution_time_s")))])
    return table(["scenario", "solved", "planning, median [s]", "[thread-s]", "slowest [s]", "execution, median [s]"], out)


def independent_table(data, name):
    """`dcgplan verify --independent` on every result of the sweeps."""
    out = []
    for (sweep,), rows in by(read_rows(data, name), "sweep").items():
        passed = sum(r["independent_exit_code"] == "0" for r in rows)
        fast = sum(r["verify_exit_code"] == "0" for r in rows)
        gap = [abs(number(r["independent_min_distance_m"]) - number(r["verify_min_distance_m"])) for r in rows]
        out.append([sweep, len(rows), f"{fast}/{len(rows)}", f"{passed}/{len(rows)}",
                    fmt(max([g for g in gap if not math.isnan(g)], default=math.nan) * 1000, 1),
                    median(stats(column(rows, "verify_s"))), median(stats(column(rows, "independent_s")))])
    return table(["sweep", "solved results", "`verify` passes", "`verify --independent` passes",
                  "largest difference of their closest approaches [mm] (as the reports print them, to 0.1 mm)",
                  "`verify`, median [s] (the whole command)", "`--independent`, median [s]"], out)


LIMIT = 300.0  # s: the paper presets' sweeps
TABLES = {
    "provenance": lambda d: provenance(d),
    "default": lambda d: dcg_table(d, "default.csv"),
    "optimize30": lambda d: dcg_table(d, "optimize30.csv"),
    "paper": lambda d: paper_table(d, "paper.csv", LIMIT),
    "paper-claim": lambda d: paper_claim(d, "paper.csv", LIMIT),
    "default-against-paper": lambda d: default_against_paper(d, "default.csv", "paper.csv", LIMIT),
    "paper-strict": lambda d: strict_table(d, "paper-strict.csv", "paper-beside-strict.csv", LIMIT),
    "paper-strict-claim": lambda d: strict_claim(d, "paper-strict.csv", "paper-beside-strict.csv", LIMIT),
    "departures": lambda d: departures_table(d, "departures.csv", LIMIT),
    "departures-claim": lambda d: departures_claim(d, "departures.csv", LIMIT),
    "ompl": lambda d: ompl_table(d, "ompl.csv"),
    "ompl-sst": lambda d: sst_claim(d, "ompl.csv"),
    "ompl-claim": lambda d: ompl_claim(d, "ompl.csv"),
    "generality": lambda d: generality_table(d, "generality.csv"),
    "generality-1-10": lambda d: generality_table(d, "generality-1-10.csv"),
    "beside-previous": lambda d: beside_previous(d, "beside-previous.csv"),
    "independent": lambda d: independent_table(d, "independent-verify.csv"),
}


def render(text, data):
    """The page with every marked table regenerated; and the names of those that changed."""
    changed = []

    def replace(match):
        name, old = match.group(1), match.group(2)
        if name not in TABLES:
            raise SystemExit(f"perfdoc: unknown table '{name}' in the page (known: {', '.join(TABLES)})")
        try:
            new = TABLES[name](data)
        except FileNotFoundError as e:
            raise SystemExit(f"perfdoc: table '{name}': no data ({e.filename})")
        if new != old:
            changed.append(name)
        return f"<!-- perfdoc:{name} -->\n{new}<!-- /perfdoc:{name} -->"

    return MARKER.sub(replace, text), changed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 when the page differs from its data")
    parser.add_argument("--doc", default=DEFAULT_DOC, help="the page (default: docs/performance.md)")
    parser.add_argument("--data", help="the CSV folder (default: performance/ next to the page)")
    args = parser.parse_args()
    data = args.data or os.path.join(os.path.dirname(os.path.abspath(args.doc)), "performance")
    with open(args.doc, encoding="utf-8") as f:
        text = f.read()
    new, changed = render(text, data)
    if args.check:
        if changed:
            print(f"perfdoc: {args.doc}: tables that differ from their data: {', '.join(changed)} "
                  f"(regenerate with scripts/perfdoc.py)", file=sys.stderr)
            return 1
        print(f"perfdoc: {args.doc}: {len(MARKER.findall(text))} tables agree with {data}")
        return 0
    if changed:
        with open(args.doc + ".tmp", "w", encoding="utf-8") as f:
            f.write(new)
        os.replace(args.doc + ".tmp", args.doc)
    print(f"perfdoc: {args.doc}: {len(changed)} tables regenerated ({', '.join(changed) or 'none changed'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
