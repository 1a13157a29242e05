#!/usr/bin/python3
"""make_result.py OUT.h5 [--unsolved] [--scenario NAME] [--seed N]: a small hand-made result file
in the layout of docs/result-format.md (two robots with two joints each; the cube is picked from the
table, lifted to 0.3 m and put down again), for testing the plotting scripts without planning."""
import argparse

import h5py
import numpy as np

p = argparse.ArgumentParser()
p.add_argument("out")
p.add_argument("--unsolved", action="store_true")
p.add_argument("--scenario", default="benchmark1")
p.add_argument("--seed", type=int, default=1)
a = p.parse_args()

s = h5py.string_dtype("utf-8")
joints = ["A/joint_1", "A/joint_2", "B/joint_1", "B/joint_2"]
modes = ["table:-z", "A:+z", "table:+z"]
with h5py.File(a.out, "w") as f:
    f.attrs.update({"format": "dcgplan-result", "format_version": 1, "dcgplan_version": "test",
                    "scenario_name": a.scenario, "seed": np.uint64(a.seed), "threads": 1,
                    "command_line": "make_result.py", "created_utc": "2000-01-01T00:00:00Z"})
    f["scenario"] = "name: " + a.scenario
    f.create_group("world/obstacles")
    f.create_group("world/robots")
    f.create_group("world/object").attrs["size"] = [0.06, 0.06, 0.06]
    g = f.create_group("world/surfaces/table")
    g.attrs["pose"] = [0, 0.3, 0, 1, 0, 0, 0]
    g.attrs["extent"] = [1.6, 1.8]
    g.attrs["velocity"] = [0, 0, 0]
    f.create_dataset("modes/name", data=modes, dtype=s)
    f.create_dataset("modes/support", data=["table", "A", "table"], dtype=s)
    f["modes/face"] = np.array([5, 4, 4], dtype=np.int32)
    f["modes/adjacency"] = np.array([[0, 1, 0], [1, 0, 1], [0, 1, 0]], dtype=np.uint8)
    f["modes/adjacency"].attrs["columns"] = np.array(modes, dtype=s)
    n = 0 if a.unsolved else 301
    t = np.linspace(0.0, 6.0, n)
    q = np.stack([np.sin(t), np.cos(t), 0.5 * t, -0.2 * t], axis=1) if n else np.zeros((0, 4))
    z = 0.03 + 0.27 * np.clip(np.sin(np.pi * (t - 1.0) / 4.0), 0, None) * ((t > 1) & (t < 5))
    pose = np.zeros((n, 7))
    pose[:, 2] = z
    pose[:, 3] = 1.0
    mode = np.where(t < 1.0, 0, np.where(t < 5.0, 1, 2)).astype(np.int32)
    tr = f.create_group("trajectory")
    tr.attrs["joint_names"] = np.array(joints, dtype=s)
    tr["t"] = t
    for name, data, cols in (("q", q, joints), ("qd", np.gradient(q, axis=0) if n > 1 else q, joints),
                             ("u", np.zeros_like(q), joints), ("object_pose", pose,
                              ["x", "y", "z", "qw", "qx", "qy", "qz"]),
                             ("object_twist", np.zeros((n, 6)), ["vx", "vy", "vz", "wx", "wy", "wz"])):
        tr[name] = data
        tr[name].attrs["columns"] = np.array(cols, dtype=s)
    tr["mode"] = mode
    k = 0 if a.unsolved else 3
    pl = f.create_group("plan")
    pl.create_dataset("kind", data=["transition", "random", "transition"][:k], dtype=s)
    pl["from_mode"] = np.array([0, 1, 1][:k], dtype=np.int32)
    pl["to_mode"] = np.array([1, 1, 2][:k], dtype=np.int32)
    pl["t_start"] = np.array([0.0, 1.0, 4.0][:k])
    pl["t_end"] = np.array([1.0, 4.0, 6.0][:k])
    pl["target_q"] = np.full((k, 4), np.nan)
    pl["target_q"].attrs["columns"] = np.array(joints, dtype=s)
    pr = f.create_group("progress")
    pr["t_wall"] = np.array([1.0, 2.0, 3.0])
    pr["tree_nodes"] = np.array([10, 25, 40])
    pr["best_execution_time"] = np.array([np.nan, np.nan, np.nan] if a.unsolved else [np.nan, 6.0, 6.0])
    r = f.create_group("result")
    r.attrs.update({"status": "time_limit" if a.unsolved else "solved",
                    "planning_time_s": 3.0, "execution_time_s": np.nan if a.unsolved else 6.0,
                    "first_solution_time_s": np.nan if a.unsolved else 2.0, "iterations": 20,
                    "tree_nodes": 40, "controllers_simulated": 100, "control_steps": 1000,
                    "qp_solves": 1000, "qp_time_s": 0.1, "distance_queries": 1000})
