#!/usr/bin/python3
"""plot_result.py OUT.h5 [--out DIR]: the plots of one dcgplan result file.

Writes DIR/NAME-joints.png (joint positions over time, a panel per robot), DIR/NAME-cube_height.png
(the cube centre's height, shaded while a gripper holds it) and DIR/NAME-modes.png (the mode
timeline and the plan's controllers), NAME being the file's name without .h5 and DIR defaulting to
the file's folder. Exit status 1 when the result holds no trajectory (no solution), 2 on bad usage.

Uses /usr/bin/python3 (Debian's numpy, h5py, matplotlib); see docs/benchmarking.md.
"""

import argparse
import os
import sys

import dcgplan_results as dr


def main():
    parser = argparse.ArgumentParser(
        description="Joint trajectories, cube height and mode timeline of a dcgplan result (PNG).")
    parser.add_argument("result", help="result file (HDF5) of dcgplan run")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: the file's folder)")
    parser.add_argument("--prefix", help="file name prefix (default: the result's name)")
    args = parser.parse_args()
    if not os.path.isfile(args.result):
        print(f"plot_result.py: error: no file {args.result}", file=sys.stderr)
        return 2
    out_dir = args.out or os.path.dirname(os.path.abspath(args.result))
    try:
        outputs = dr.plot_result_file(args.result, out_dir, args.prefix)
    except ValueError as e:
        print(f"plot_result.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"plot_result.py: error: {args.result}: {e}", file=sys.stderr)
        return 2
    for p in outputs:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
