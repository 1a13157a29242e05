#!/usr/bin/python3
"""execution_stretch.py SWEEP_FOLDER [--trials N]: the tables of docs/execution.md beyond the main
one, on the plans of a run of scripts/execution_sweep.sh (its closed-static/ and closed-belt/
result files):

- open loop with each difference alone (benchmarks 1-4), to show where it fails;
- the closed loop with larger differences, one at a time, and with noisy sensing (benchmarks 1-4;
  the belt on benchmark 5), to show how far it stretches.

Runs `dcgplan execute --json` ($DCGPLAN, else build/app/dcgplan) two at a time, one thread each,
and prints the Markdown tables.
"""
import argparse
import concurrent.futures
import glob
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DCGPLAN = os.environ.get("DCGPLAN", os.path.join(HERE, "..", "build", "app", "dcgplan"))

OPEN_LOOP = ["cube_position=0.001", "cube_position=0.005", "cube_yaw=0.01", "cube_yaw=0.17", "start_q=0.001", "start_q=0.05"]
CLOSED_LOOP = ["cube_position=0.05", "cube_position=0.1", "cube_yaw=0.5", "cube_yaw=1.0", "start_q=0.1", "start_q=0.2",
               "sensing=0.001", "sensing=0.002", "sensing=0.005"]
BELT = ["belt_speed=0.5", "belt_speed=0.8"]


def execute(plan, perturb, mode, trials):
    out = subprocess.run([DCGPLAN, "execute", plan, "--json", "--threads", "1", "--trials", str(trials), "--mode", mode,
                          "--perturb", perturb], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def table(title, runs, trials):
    """runs: [(label, perturb, mode, plans)]."""
    jobs = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for label, perturb, mode, plans in runs:
            jobs.append((label, perturb, mode, [pool.submit(execute, p, perturb, mode, trials) for p in plans]))
        print(f"| {title} | difference | plans | trials | success | failures |")
        print("|---|---|---:|---:|---:|---|")
        for label, perturb, mode, futures in jobs:
            results = [f.result() for f in futures]
            n = sum(r["trials"] for r in results)
            ok = sum(r["succeeded"] for r in results)
            failures = {}
            for r in results:
                for cause, count in r["failures"].items():
                    failures[cause] = failures.get(cause, 0) + count
            text = ", ".join(f"{c} {k}" for c, k in sorted(failures.items(), key=lambda x: -x[1])) or "none"
            print(f"| {label} | {perturb} | {len(results)} | {n} | {100.0 * ok / n:.1f} % | {text} |")
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_folder")
    parser.add_argument("--trials", type=int, default=100)
    args = parser.parse_args()
    static = sorted(glob.glob(os.path.join(args.sweep_folder, "closed-static", "*.h5")))
    belt = sorted(glob.glob(os.path.join(args.sweep_folder, "closed-belt", "*.h5")))
    if not static or not belt:
        print(f"execution_stretch.py: no plans in {args.sweep_folder}/closed-static and closed-belt", file=sys.stderr)
        return 2
    table("open loop", [("benchmarks 1-4", p, "open-loop", static) for p in OPEN_LOOP], args.trials)
    table("closed loop", [("benchmarks 1-4", p, "closed-loop", static) for p in CLOSED_LOOP] +
          [("benchmark 5", p, "closed-loop", belt) for p in BELT], args.trials)
    return 0


if __name__ == "__main__":
    sys.exit(main())
