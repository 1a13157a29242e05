#!/usr/bin/python3
"""Both verifiers on every solved result of some sweeps: `dcgplan verify` and `dcgplan verify
--independent` (the second verifier, which shares no code with the planner), one CSV row per
result with their exit codes and smallest distances, and the verifiers' build (`dcgplan --version`). docs/performance.md's table "Both verifiers"
is made from it (scripts/perfdoc.py).

    scripts/verify_sweeps.py OUT.csv NAME=RUN_FOLDER...

dcgplan: $DCGPLAN if set, else the build's (build/app/dcgplan). Results whose robots need a
package path (the Panda) need ROS_PACKAGE_PATH as for planning them.
"""
import csv
import os
import re
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLOSEST = re.compile(r"closest approach: (-?[0-9.]+) mm")


def check(dcgplan, path, independent):
    """Exit code, smallest distance (m; "" when not reported) and seconds of one verifier."""
    command = [dcgplan, "verify", path] + (["--independent"] if independent else [])
    start = time.monotonic()
    run = subprocess.run(command, capture_output=True, text=True)
    seconds = time.monotonic() - start
    closest = CLOSEST.search(run.stdout)
    if run.returncode not in (0, 1):
        print(f"verify_sweeps: {' '.join(command)}: exit {run.returncode}: {run.stderr.strip()}", file=sys.stderr)
    return run.returncode, float(closest.group(1)) / 1000 if closest else "", seconds


def main(argv):
    if len(argv) < 3 or any("=" not in a for a in argv[2:]):
        print(__doc__, file=sys.stderr)
        return 2
    dcgplan = os.environ.get("DCGPLAN") or os.path.join(REPO, "build", "app", "dcgplan")
    version = subprocess.run([dcgplan, "--version"], capture_output=True, text=True, check=True).stdout.strip()
    rows = []
    for assignment in argv[2:]:
        sweep, folder = assignment.split("=", 1)
        with open(os.path.join(folder, "summary.csv"), newline="") as f:
            for r in csv.DictReader(f):
                if r["status"] != "solved":
                    continue
                path = os.path.join(folder, r["job"] + ".h5")
                fast, independent = check(dcgplan, path, False), check(dcgplan, path, True)
                rows.append({"sweep": sweep, "job": r["job"], "verifier": version, "verify_exit_code": fast[0], "verify_min_distance_m": fast[1],
                             "verify_s": f"{fast[2]:.3f}", "independent_exit_code": independent[0],
                             "independent_min_distance_m": independent[1], "independent_s": f"{independent[2]:.3f}"})
    with open(argv[1] + ".tmp", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["sweep", "job"])
        writer.writeheader()
        writer.writerows(rows)
    os.replace(argv[1] + ".tmp", argv[1])
    failed = [r for r in rows if r["verify_exit_code"] != 0 or r["independent_exit_code"] != 0]
    print(f"verify_sweeps: {len(rows)} results, {len(failed)} refused by a verifier -> {argv[1]}")
    for r in failed:
        print(f"  {r['sweep']}/{r['job']}: verify {r['verify_exit_code']}, --independent {r['independent_exit_code']}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
