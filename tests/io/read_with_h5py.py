#!/usr/bin/python3
"""Reads dcgplan result files with h5py only (no dcgplan), as docs/result-format.md shows.

Usage: read_with_h5py.py FULL.h5 FAILED.h5 -- the first a result with every part, the second one
with an empty trajectory. Exits non-zero with a message when the layout is not as documented.
"""
import sys

import h5py
import numpy as np


def check(condition, message):
    if not condition:
        print("read_with_h5py: " + message, file=sys.stderr)
        sys.exit(1)


def as_str(value):
    return value.decode("utf-8") if isinstance(value, bytes) else str(value)


def check_columns(f):
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.ndim == 2:
            check("columns" in obj.attrs, f"{name}: no columns attribute")
            check(len(obj.attrs["columns"]) == obj.shape[1], f"{name}: columns do not match the shape")
    f.visititems(visit)


full, failed = sys.argv[1], sys.argv[2]
with h5py.File(full, "r") as f:
    check(as_str(f.attrs["format"]) == "dcgplan-result", "format")
    check(int(f.attrs["format_version"]) == 1, "format_version")
    check("θ" in as_str(f.attrs["command_line"]), "UTF-8 command line")
    check(as_str(f.attrs["scenario_name"]) == "benchmark2", "scenario_name")
    yaml = f["scenario"][()]
    check("benchmark2" in as_str(yaml), "/scenario text")
    names = [as_str(n) for n in f["trajectory"].attrs["joint_names"]]
    check(names[0] == "A/joint_1" and len(names) == 14, "trajectory joint_names")
    q = f["trajectory/q"][()]
    check(q.shape == (51, 14), "q shape")
    check([as_str(c) for c in f["trajectory/q"].attrs["columns"]] == names, "q columns")
    check([as_str(c) for c in f["trajectory/object_pose"].attrs["columns"]] == ["x", "y", "z", "qw", "qx", "qy", "qz"],
          "object_pose columns")
    t = f["trajectory/t"][()]
    check(np.all(np.diff(t) > 0), "t increasing")
    check(f["modes/adjacency"].shape == (24, 24), "adjacency")
    check(f["modes/face"].dtype == np.int32, "face dtype")
    robot = f["world/robots/A"]
    check(robot.attrs["base_pose"].shape == (7,), "base_pose")
    check(as_str(robot.attrs["tool_link"]) == "tool", "tool_link")
    check("<robot" in as_str(robot["urdf"][()]), "urdf text")
    check(len(robot.attrs["locked_joints"]) == 0, "locked_joints empty list")
    check(as_str(f["result"].attrs["status"]) == "solved", "status")
    outcomes = dict(zip([as_str(n) for n in f["result/outcome_names"]], f["result/outcome_counts"][()]))
    check(outcomes["collision"] == 250, "outcomes")
    check(np.isnan(f["plan/target_q"][1, 0]), "NaN target of a transition")
    check(f["world/obstacles/tetra/vertices"].shape == (4, 3), "mesh vertices")
    check("tree" in f, "tree")
    check_columns(f)
with h5py.File(failed, "r") as f:
    check(f["trajectory/q"].shape == (0, 14), "empty q shape")
    check(f["trajectory/t"].shape == (0,), "empty t")
    check(len(f["world/obstacles"]) == 0, "empty obstacles group")
    check("tree" not in f, "no tree")
    check_columns(f)
print("read_with_h5py: OK")
