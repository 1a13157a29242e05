"""The Python module dcgplan: scenarios, planning, result files, the verifier (docs/python.md)."""
import os
import subprocess
import re
import shutil
import signal
import threading
import time

import h5py
import numpy as np
import pytest

import dcgplan

DIAGNOSTIC = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<column>\d+): ")


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def texts(values):
    return [text(v) for v in values]


# --- scenarios ------------------------------------------------------------------------------

def test_load_scenario_reads_benchmark1(benchmark1, source_dir):
    s = benchmark1
    assert s.name == "benchmark1"
    assert s.file == str(source_dir / "scenarios" / "benchmark1.yaml")
    assert s.robot_names == ["A", "B"]
    assert [r.name for r in s.robots] == ["A", "B"]
    assert s.robots[0].joint_names == [f"joint_{i}" for i in range(1, 8)]
    assert s.joint_names == [f"{r}/joint_{i}" for r in "AB" for i in range(1, 8)]
    assert s.robots[0].start.shape == (7,)
    assert np.all(s.robots[0].position_lower < s.robots[0].position_upper)
    assert s.mode_count == 24 and len(s.modes) == 24
    assert "table:-z" in s.modes and "A:+x" in s.modes
    assert s.surfaces == ["table", "belt"]
    assert s.goal["support"] == "table"
    np.testing.assert_allclose(s.goal["position_min"][:2], [0.50, 0.50])
    np.testing.assert_allclose(s.goal["position_max"][:2], [0.60, 0.60])
    np.testing.assert_allclose(s.object["size"], [0.06, 0.06, 0.06])
    assert s.object["start_support"] == "table"
    assert s.planner["strategy"] == "informed" and s.planner["time_limit"] > 0
    assert s.planner["informed_targets"] == ["goal", "handover", "grasp"]
    assert s.controller["dt"] == pytest.approx(0.01)
    assert "benchmark1" in repr(s) and "24 modes" in repr(s)


def test_from_yaml_equals_the_file(benchmark1):
    again = dcgplan.Scenario.from_yaml(benchmark1.yaml, name=benchmark1.file)
    assert again.name == benchmark1.name
    assert again.yaml == benchmark1.yaml
    assert again.modes == benchmark1.modes
    assert again.joint_names == benchmark1.joint_names
    np.testing.assert_array_equal(again.robots[1].start, benchmark1.robots[1].start)


def test_from_yaml_reports_every_diagnostic_at_string():
    yaml = "name: broken\nrobts: []\nobject: {size: [0.06, 0.06]}\n"
    with pytest.raises(dcgplan.ScenarioError) as caught:
        dcgplan.Scenario.from_yaml(yaml)
    error = caught.value
    assert isinstance(error, ValueError) and isinstance(error, dcgplan.InputError)
    assert len(error.diagnostics) >= 2
    for d in error.diagnostics:
        assert d.file == "<string>" and d.line >= 1 and d.column >= 1
        assert DIAGNOSTIC.match(str(d)), str(d)
    assert str(error) == "\n".join(str(d) for d in error.diagnostics)
    assert "<string>:2:1: robts: unknown key 'robts'" in str(error)
    assert any(d.key == "object.size" and d.line == 3 for d in error.diagnostics)


def test_load_scenario_reports_every_diagnostic_of_a_file(source_dir):
    path = source_dir / "tests" / "data" / "invalid" / "several-errors.yaml"
    expected = (path.with_suffix(".expected")).read_text().splitlines()
    with pytest.raises(dcgplan.ScenarioError) as caught:
        dcgplan.load_scenario(path)
    assert str(caught.value).splitlines() == [f"{path}:{line}" for line in expected]
    assert [(d.line, d.column) for d in caught.value.diagnostics] == [
        tuple(int(n) for n in line.split(":")[:2]) for line in expected]


def test_load_scenario_of_a_missing_file(tmp_path):
    with pytest.raises(dcgplan.ScenarioError, match="cannot open the file") as caught:
        dcgplan.load_scenario(tmp_path / "nothing.yaml")
    assert caught.value.diagnostics[0].file == str(tmp_path / "nothing.yaml")


# --- planning -------------------------------------------------------------------------------

def test_plan_solves_benchmark1_and_writes_the_file(solved):
    result, output, _, _, _ = solved
    assert result.status == "solved" and result.solved
    assert result.file == str(output) and output.exists()
    assert result.scenario_name == "benchmark1" and result.seed == 1 and result.threads == 1
    assert "dcgplan.plan(benchmark1, seed=1, threads=1" in result.command_line
    assert 0 < result.planning_time_s < 60 and result.execution_time_s > 1
    assert result.tree_nodes > 1 and result.iterations > 0 and result.controllers_simulated > 0
    assert sum(result.outcomes.values()) == result.controllers_simulated
    tr = result.trajectory
    n = len(tr)
    assert n > 100 and tr.q.shape == (n, 14) and tr.qd.shape == (n, 14) and tr.u.shape == (n, 14)
    assert tr.t.shape == (n,) and tr.object_pose.shape == (n, 7) and tr.object_twist.shape == (n, 6)
    assert np.all(np.diff(tr.t) > 0)
    assert tr.t[-1] == pytest.approx(result.execution_time_s)
    assert tr.mode_names[0] == "table:-z" and tr.mode_names[-1].startswith("table:")
    assert list(tr.mode_names) == [result.modes[i] for i in tr.mode]
    assert not tr.q.flags.writeable  # a view of the result, read-only
    plan = result.plan
    assert len(plan) >= 2 and plan[0]["from_mode"] == "table:-z"
    assert {c["kind"] for c in plan} <= {"random", "transition"}
    assert all((c["target_q"] is None) == (c["kind"] == "transition") for c in plan)
    assert result.summary()["plan_controllers"] == len(plan)
    assert 0 < result.summary()["route_bound_s"] <= result.execution_time_s
    assert 0 < result.summary()["max_torque_ratio"] <= 1  # torque limits on: our arm has inertials
    assert len(result.progress["t_wall"]) >= 1


def test_plan_without_torque_limits(benchmark1):
    assert benchmark1.controller["torque_limits"] is True
    assert list(benchmark1.robots[0].effort_limit) == [320, 320, 176, 176, 110, 40, 40]
    assert benchmark1.object["mass"] == 0.2 and benchmark1.object["friction"] == 0.5
    result = dcgplan.plan(benchmark1, seed=1, threads=1, time_limit=30, torque_limits=False)
    assert result.solved
    assert 0 < result.summary()["max_torque_ratio"]  # still measured


def test_plan_with_a_preset_names_it_and_what_differs(benchmark1):
    result = dcgplan.plan(benchmark1, seed=1, threads=1, time_limit=3, preset="paper-strict", shortcut=True)
    summary = result.summary()
    assert summary["preset"] == "paper-strict"
    assert summary["settings"] == "time_limit=3 shortcut=1"  # besides the preset's own choices
    assert summary["dcgplan_commit"] != ""
    with pytest.raises(ValueError, match="preset must be 'default', 'paper' or 'paper-strict'"):
        dcgplan.plan(benchmark1, preset="strict")
    with pytest.raises(ValueError, match="give one of them"):
        dcgplan.plan(benchmark1, paper=True, preset="paper-strict")
    # Controller keys by name, after the preset: --paper with the fail-fast rules off.
    by_keys = dcgplan.plan(benchmark1, seed=1, threads=1, time_limit=2, paper=True, controller={"fail_fast": False})
    assert by_keys.summary()["settings"] == "time_limit=2 fail_fast=0"
    with pytest.raises(dcgplan.InputError, match="'kpp': not a controller key"):
        dcgplan.plan(benchmark1, controller={"kpp": 1})


def test_plan_arrays_equal_the_files_datasets(solved):
    result, output, _, _, _ = solved
    tr = result.trajectory
    with h5py.File(output, "r") as f:
        for name in ("t", "q", "qd", "u", "object_pose", "object_twist", "mode"):
            np.testing.assert_array_equal(getattr(tr, name), f["trajectory"][name][()], err_msg=name)
        assert texts(f["trajectory/q"].attrs["columns"]) == tr.joint_names == result.joint_names
        modes = texts(f["modes/name"][()])
        assert modes == result.modes
        assert list(tr.mode_names) == [modes[i] for i in f["trajectory/mode"][()]]
        attrs = f["result"].attrs
        assert text(attrs["status"]) == result.status
        for key, value in result.statistics.items():
            assert attrs[key] == value or (np.isnan(attrs[key]) and np.isnan(value)), key
        assert texts(f["plan/kind"][()]) == [c["kind"] for c in result.plan]
        np.testing.assert_array_equal(f["plan/t_start"][()], [c["t_start"] for c in result.plan])
        np.testing.assert_array_equal(f["progress/tree_nodes"][()], result.progress["tree_nodes"])
        assert dict(zip(texts(f["result/outcome_names"][()]), f["result/outcome_counts"][()])) == result.outcomes
        assert text(f.attrs["command_line"]) == result.command_line


def test_read_result_equals_plans_result(solved):
    result, output, _, _, _ = solved
    back = dcgplan.read_result(output)
    assert back.file == str(output)
    assert back.summary() == result.summary()
    assert back.statistics == result.statistics and back.outcomes == result.outcomes
    assert back.modes == result.modes and back.joint_names == result.joint_names
    assert back.created_utc == result.created_utc and back.scenario_yaml == result.scenario_yaml
    for name in ("t", "q", "qd", "u", "object_pose", "object_twist", "mode", "mode_names"):
        np.testing.assert_array_equal(getattr(back.trajectory, name), getattr(result.trajectory, name), err_msg=name)
    assert len(back.plan) == len(result.plan)
    for a, b in zip(back.plan, result.plan):
        assert {k: v for k, v in a.items() if k != "target_q"} == {k: v for k, v in b.items() if k != "target_q"}
        np.testing.assert_array_equal(a["target_q"], b["target_q"]) if a["target_q"] is not None else None
    for key in ("t_wall", "tree_nodes", "best_execution_time"):
        np.testing.assert_array_equal(back.progress[key], result.progress[key])


def test_verify_accepts_the_plan(solved):
    result, output, _, _, _ = solved
    report = dcgplan.verify(output)
    assert report["ok"] is True and report["violations"] == [] and report["violation_count"] == 0
    assert report["samples"] == len(result.trajectory) and report["joints"] == 14
    assert report["scenario"] == "benchmark1" and report["status"] == "solved"
    assert report["checked_pairs"] > 0 and report["excluded_pairs"]
    assert "OK: no violations" in report["text"]
    assert dcgplan.verify(result)["ok"] is True  # the same checks on the object


def test_verify_reports_a_tampered_trajectory(solved, tmp_path):
    _, output, _, _, _ = solved
    tampered = tmp_path / "tampered.h5"
    shutil.copy(output, tampered)
    with h5py.File(tampered, "r+") as f:
        q = f["trajectory/q"]
        row = q[50]
        row[3] += 0.5  # A/joint_4 jumps: not what its velocity says
        q[50] = row
    report = dcgplan.verify(tampered)
    assert report["ok"] is False
    assert report["counts"].get("joint_continuity", 0) > 0
    jump = [v for v in report["violations"] if v["kind"] == "joint_continuity"]
    assert jump and jump[0]["subject"] == "A/joint_4" and jump[0]["first_sample"] in (50, 51)
    assert "joint_continuity" in report["text"]
    independent = dcgplan.verify(tampered, independent=True)
    assert independent["verifier"] == "independent" and independent["ok"] is False
    assert independent["counts"] == report["counts"]


def test_verify_independent_agrees_with_verify(solved):
    result, output, _, _, _ = solved
    fast, independent = dcgplan.verify(output), dcgplan.verify(result, independent=True)
    assert fast["verifier"] == "fast" and independent["verifier"] == "independent"
    assert independent["ok"] is True and "OK: no violations" in independent["text"]
    assert independent["checked_pairs"] == fast["checked_pairs"]
    pairs = lambda report: sorted((min(p["a"], p["b"]), max(p["a"], p["b"]), p["reason"]) for p in report["excluded_pairs"])
    assert pairs(independent) == pairs(fast)
    assert abs(independent["min_distance"] - fast["min_distance"]) <= 1e-4
    assert np.isnan(independent["min_distance_mesh"])  # benchmark 1 has no meshes
    with pytest.raises(TypeError):
        dcgplan.verify(output, 5, True)  # independent is a keyword


def test_plan_releases_the_gil(solved):
    _, _, ticks, start, end = solved
    during = [t for t in ticks if start < t < end]
    # Ticks every 5 ms, from a thread that runs only without the GIL held by plan().
    assert end - start > 0.2, "the plan was too short to tell"
    assert len(during) >= 0.25 * (end - start) / 0.005, (len(during), end - start)


def test_plan_is_stopped_by_ctrl_c(source_dir, tmp_path):
    # A scenario without a solution: only the time limit or a stop ends the search.
    scenario = dcgplan.load_scenario(source_dir / "tests" / "data" / "scenarios" / "enclosed_goal.yaml")
    output = tmp_path / "stopped.h5"
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            dcgplan.plan(scenario, seed=1, threads=1, time_limit=60, output=output)
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert 0.9 < elapsed < 15, f"plan() returned after {elapsed:.1f} s; Ctrl-C came after 1 s"
    interrupted = caught.value.result
    assert interrupted.status == "interrupted" and interrupted.file == str(output)
    assert 0 <= interrupted.planning_time_s < 15
    assert len(interrupted.trajectory) == 0
    assert dcgplan.read_result(output).status == "interrupted"
    assert [p.name for p in tmp_path.iterdir()] == ["stopped.h5"]  # no temporary file left
    # Why there is no plan, in words, in the Result and in the file alike.
    assert interrupted.diagnosis.startswith("the cube reached "), interrupted.diagnosis
    assert "A placing the cube on table" in interrupted.diagnosis, interrupted.diagnosis
    assert dcgplan.read_result(output).diagnosis == interrupted.diagnosis


def test_plan_reports_progress_and_an_exception_from_it_stops_the_search(source_dir, tmp_path):
    scenario = dcgplan.load_scenario(source_dir / "tests" / "data" / "scenarios" / "enclosed_goal.yaml")
    output = tmp_path / "stopped.h5"
    samples, threads = [], set()

    class Enough(Exception):
        pass

    def progress(sample):
        samples.append(sample)
        threads.add(threading.get_ident())
        if len(samples) == 2:
            raise Enough("two progress samples are enough")

    start = time.monotonic()
    with pytest.raises(Enough) as caught:
        dcgplan.plan(scenario, seed=1, threads=1, time_limit=60, output=output, progress=progress)
    assert time.monotonic() - start < 20
    assert len(samples) == 2 and threads == {threading.get_ident()}  # called in the calling thread
    assert set(samples[0]) == {"t_wall", "tree_nodes", "modes_reached", "nodes_per_second", "best_execution_time"}
    assert 0 < samples[0]["t_wall"] < samples[1]["t_wall"] and samples[1]["tree_nodes"] >= samples[0]["tree_nodes"] > 0
    assert np.isnan(samples[1]["best_execution_time"])  # no solution exists
    assert caught.value.result.status == "interrupted"
    assert dcgplan.read_result(output).status == "interrupted"
    with pytest.raises(TypeError, match="progress must be callable"):
        dcgplan.plan(scenario, progress=42)


def test_plan_with_an_ompl_planner_and_its_parameters(benchmark1, tmp_path):
    output = tmp_path / "est.h5"
    result = dcgplan.plan(benchmark1, seed=3, planner="ompl-est", output=output, time_limit=60,
                          planner_parameters={"goal_bias": "0.1"})
    assert result.status == "solved" and result.threads == 1  # OMPL's planners run one thread
    assert dcgplan.verify(output)["ok"]
    with h5py.File(output) as f:
        assert text(f.attrs["planner"]) == "ompl-est"
    with pytest.raises(ValueError, match="ompl-est has no parameter 'radius'"):
        dcgplan.plan(benchmark1, planner="ompl-est", planner_parameters={"radius": "1"})


def test_plan_refuses_bad_arguments(benchmark1, source_dir, tmp_path):
    with pytest.raises(ValueError, match="strategy must be 'informed' or 'uniform'"):
        dcgplan.plan(benchmark1, strategy="greedy")
    with pytest.raises(ValueError, match="threads must be at least 1"):
        dcgplan.plan(benchmark1, threads=0)
    with pytest.raises(ValueError, match="time_limit must be greater than 0, not -1"):
        dcgplan.plan(benchmark1, time_limit=-1)
    with pytest.raises(ValueError, match="unknown planner 'rrt'"):
        dcgplan.plan(benchmark1, planner="rrt")
    with pytest.raises(ValueError, match="informed_targets: expected a list of 'goal', 'handover', 'grasp'"):
        dcgplan.plan(benchmark1, informed_targets=["goal", "goal"])
    with pytest.raises(dcgplan.InputError) as caught:
        dcgplan.plan(benchmark1, output=tmp_path / "no" / "such" / "folder" / "x.h5")
    assert caught.value.diagnostics and not (tmp_path / "no").exists()
    unreachable = dcgplan.load_scenario(source_dir / "tests" / "data" / "scenarios" / "unreachable_goal.yaml")
    with pytest.raises(dcgplan.ScenarioError) as caught:
        dcgplan.plan(unreachable, output=tmp_path / "bad.h5")
    assert "unreachable_goal.yaml:20:3: goal: no robot's tool reaches the goal region" in str(caught.value)
    assert not (tmp_path / "bad.h5").exists()


def test_plan_errors_are_one_line_naming_the_argument(benchmark1):
    cases = [
        (dict(seeds=2), TypeError, "plan() got an unexpected keyword argument 'seeds' (did you mean 'seed'?)"),
        (dict(time_limit="5"), TypeError, "time_limit must be a number (int or float), not str ('5')"),
        (dict(seed=-1), ValueError, "seed must be at least 0, not -1"),
        (dict(seed=1.5), TypeError, "seed must be an int, not float (1.5)"),
        (dict(threads=0), ValueError, "threads must be at least 1, not 0"),
        (dict(fail_fast=1), TypeError, "fail_fast must be True or False, not int (1)"),
        (dict(informed_targets="goal"), TypeError, "informed_targets must be a list of str, not str ('goal')"),
        (dict(controller={"kp": "high"}), TypeError, "controller['kp'] must be a number or True/False, not str ('high')"),
        (dict(progress=3), TypeError, "progress must be callable or None, not int (3)"),
        (dict(output=5), TypeError, "output must be a path (str or os.PathLike), not int (5)"),
    ]
    for kwargs, error, message in cases:
        with pytest.raises(error) as caught:
            dcgplan.plan(benchmark1, **kwargs)
        assert str(caught.value) == message, kwargs
    with pytest.raises(TypeError) as caught:
        dcgplan.plan(benchmark1, 1, 1, 5, "informed", "informed", 0.0, "dcg", None, False)
    assert str(caught.value).startswith("plan() takes at most 9 positional arguments (scenario, seed, threads,")
    with pytest.raises(TypeError, match="plan\\(\\) got multiple values for argument 'seed'"):
        dcgplan.plan(benchmark1, 1, seed=1)
    with pytest.raises(TypeError, match="scenario must be a dcgplan.Scenario or a scenario file's path"):
        dcgplan.plan(42)
    with pytest.raises(TypeError, match="missing its argument 'scenario'"):
        dcgplan.plan(seed=1)
    assert dcgplan.plan.__doc__.startswith("plan(scenario, seed=None, threads=None, time_limit=None,")


def test_plan_takes_a_path_and_a_result_is_saved_afterwards(source_dir, tmp_path):
    path = source_dir / "scenarios" / "benchmark1.yaml"
    result = dcgplan.plan(path, seed=1, threads=1, time_limit=60)  # an os.PathLike; a str works alike
    assert result.solved and result.file is None and result.scenario_name == "benchmark1"
    out = tmp_path / "saved.h5"
    result.save(out)
    assert result.file == str(out) and [p.name for p in tmp_path.iterdir()] == ["saved.h5"]
    again = dcgplan.read_result(out)
    assert again.status == "solved" and again.execution_time_s == result.execution_time_s
    assert np.array_equal(again.trajectory.q, result.trajectory.q)
    assert dcgplan.verify(out)["ok"]
    with pytest.raises(OSError):
        result.save(tmp_path / "no" / "such" / "folder" / "x.h5")
    with pytest.raises(dcgplan.ScenarioError):
        dcgplan.plan(str(tmp_path / "missing.yaml"))


# --- result files ---------------------------------------------------------------------------

def test_view_and_export_write_what_the_commands_write(solved, tmp_path):
    # The same bytes as `dcgplan export` for the CSV and the driver's files; a page of the plan.
    solved, _, *_ = solved
    written = dcgplan.export(solved, csv=tmp_path / "traj.csv", joint_trajectory=tmp_path / "driver", rate=50)
    assert [os.path.basename(p) for p in written] == ["traj.csv", "A.yaml", "A.csv", "B.yaml", "B.csv",
                                                      "gripper_events.yaml", "gripper_events.csv"]
    exe = os.environ.get("DCGPLAN_EXECUTABLE")
    assert exe, "DCGPLAN_EXECUTABLE names the dcgplan program"
    subprocess.run([exe, "export", solved.file, "--csv", str(tmp_path / "cli.csv"), "--joint-trajectory",
                    str(tmp_path / "cli"), "--rate", "50"], check=True, capture_output=True)
    assert (tmp_path / "traj.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    for name in ["A.yaml", "B.csv", "gripper_events.csv"]:
        assert (tmp_path / "driver" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    rows = (tmp_path / "traj.csv").read_text().splitlines()
    assert len(rows) == len(solved.trajectory.t) + 1
    page = dcgplan.view(solved.file, tmp_path / "plan.html", verify=True, title="my plan")
    html = (tmp_path / "plan.html").read_text()
    assert page == tmp_path / "plan.html" and "<title>my plan · dcgplan</title>" in html and "OK: no violations" in html
    with pytest.raises(ValueError, match="give gltf=, csv= or joint_trajectory="):
        dcgplan.export(solved)
    with pytest.raises(OSError):
        dcgplan.view(solved, tmp_path / "no" / "such" / "page.html")


def test_export_of_a_result_without_a_plan_is_refused_and_writes_nothing(source_dir, tmp_path):
    failed = dcgplan.plan(source_dir / "tests" / "data" / "scenarios" / "enclosed_goal.yaml", seed=1, threads=1, time_limit=0.5)
    assert not failed.solved
    with pytest.raises(dcgplan.InputError, match="no trajectory to export"):
        dcgplan.export(failed, csv=tmp_path / "never.csv", joint_trajectory=tmp_path / "never")
    assert list(tmp_path.iterdir()) == []
    dcgplan.view(failed, tmp_path / "failed.html")  # its start, and the nodes nearest the goal
    assert (tmp_path / "failed.html").stat().st_size > 0


def test_read_result_refuses_what_is_not_a_result(tmp_path):
    not_hdf5 = tmp_path / "notes.h5"
    not_hdf5.write_text("not HDF5\n")
    with pytest.raises(dcgplan.ResultFileError) as caught:
        dcgplan.read_result(not_hdf5)
    assert isinstance(caught.value, ValueError)
    assert caught.value.diagnostics[0].file == str(not_hdf5)
    with pytest.raises(dcgplan.ResultFileError):
        dcgplan.verify(tmp_path / "missing.h5")
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f.attrs["format"] = "something-else"
    with pytest.raises(dcgplan.ResultFileError, match="not a dcgplan result file"):
        dcgplan.read_result(tmp_path / "other.h5")


# --- the reference --------------------------------------------------------------------------

def test_execute_a_plan_in_perturbed_worlds(solved):
    result, output, _, _, _ = solved
    summary = dcgplan.execute(output, trials=4, seed=2, perturb={"cube_position": 0.02, "start_q": 0.05}, threads=2)
    for key in ("trials", "succeeded", "success_rate", "redraws", "replans", "failures", "execution_time_s"):
        assert key in summary
    assert summary["trials"] == 4 and len(summary["results"]) == 4
    assert summary["succeeded"] + sum(summary["failures"].values()) == 4
    assert summary["perturb"] == "cube_position=0.02 start_q=0.05" and summary["mode"] == "closed-loop"
    for trial in summary["results"]:
        assert np.hypot(*trial["cube_offset"]) <= 0.02
        assert max(abs(v) for v in trial["start_offset"]) <= 0.05 + 1e-12
        assert trial["succeeded"] == (trial["cause"] == "")
        if trial["succeeded"]:
            assert dcgplan.verify(trial["result"])["ok"]
    again = dcgplan.execute(result, trials=4, seed=2, perturb={"cube_position": 0.02, "start_q": 0.05}, threads=1)
    assert [t["cube_offset"] for t in again["results"]] == [t["cube_offset"] for t in summary["results"]]
    exact = dcgplan.execute(result, trials=1, mode="open-loop")
    assert exact["succeeded"] == 1
    np.testing.assert_array_equal(exact["results"][0]["result"].trajectory.q, result.trajectory.q)


def test_execute_refuses_bad_arguments(solved, tmp_path):
    result, output, _, _, _ = solved
    with pytest.raises(ValueError, match="unknown perturbation 'cube_size'"):
        dcgplan.execute(result, perturb={"cube_size": 0.1})
    with pytest.raises(ValueError, match="must not be negative"):
        dcgplan.execute(result, perturb={"cube_yaw": -1})
    with pytest.raises(ValueError, match="mode"):
        dcgplan.execute(result, mode="sideways")
    with pytest.raises(ValueError, match="trials"):
        dcgplan.execute(result, trials=0)
    with pytest.raises(ValueError, match="closed loop"):
        dcgplan.execute(result, mode="open-loop", replan=True)
    with pytest.raises(dcgplan.ResultFileError):
        dcgplan.execute(tmp_path / "missing.h5")


def test_simulate_a_plan_in_mujoco(solved, tmp_path):
    result, output, _, _, _ = solved
    report = dcgplan.simulate(output, settle=0.5)
    for key in ("goal_reached", "max_torque_ratio", "max_tracking_error_m", "contacts", "final_object_pose", "failures"):
        assert key in report
    assert report["goal_reached"] and report["ok"] and report["failures"] == []
    assert 0 < report["max_torque_ratio"] <= 1 and report["max_tracking_error_m"] < 0.005
    assert report["simulated_s"] == pytest.approx(report["plan_duration_s"] + 0.5)
    final = np.array(report["final_object_pose"])
    assert np.linalg.norm(final[:3] - result.trajectory.object_pose[-1, :3]) < 0.01
    # The simulated trajectory as a Result: saved, it verifies as a file; the held cube is where the
    # planned one was, within the controller's error.
    with_trajectory = dcgplan.simulate(result, settle=0.5, trajectory=True)
    sim = with_trajectory["result"].trajectory
    n = result.trajectory.t.shape[0]
    assert sim.q.shape[0] > n and sim.q.shape[1] == result.trajectory.q.shape[1]
    assert np.max(np.abs(sim.object_pose[:n, :3] - result.trajectory.object_pose[:, :3])) < 0.01
    # A robot without inertias is refused by name; so is a file that is not there.
    massless = tmp_path / "massless.h5"
    shutil.copy(output, massless)
    with h5py.File(massless, "r+") as f:
        urdf = f["/world/robots/A/urdf"][()]
        urdf = urdf.decode() if isinstance(urdf, bytes) else urdf
        del f["/world/robots/A/urdf"]
        f.create_dataset("/world/robots/A/urdf", data=re.sub(r"<inertial>.*?</inertial>", "", urdf, flags=re.S),
                         dtype=h5py.string_dtype())
    with pytest.raises(dcgplan.ResultFileError, match="robot A.*lacks <inertial>"):
        dcgplan.simulate(massless)
    with pytest.raises(dcgplan.ResultFileError):
        dcgplan.simulate(tmp_path / "missing.h5")
    with pytest.raises(ValueError, match="settle"):
        dcgplan.simulate(result, settle=-1)


def test_every_function_class_and_property_has_a_docstring():
    assert dcgplan.__doc__ and dcgplan.__version__
    public = [name for name in dir(dcgplan) if not name.startswith("_")]
    assert {"load_scenario", "Scenario", "plan", "Result", "Trajectory", "read_result", "verify",
            "ScenarioError", "ResultFileError", "InputError", "Diagnostic", "Robot"} <= set(public)
    missing = []
    for name in public:
        obj = getattr(dcgplan, name)
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            for attr, member in vars(obj).items():
                if attr.startswith("_") or attr == "__len__":
                    continue
                if not (getattr(member, "__doc__", None) or "").strip():
                    missing.append(f"{name}.{attr}")
    assert not missing, f"no docstring: {missing}"


# --- scenarios as data -----------------------------------------------------------------------

def test_a_scenario_round_trips_through_a_dict_and_yaml(benchmark1, tmp_path):
    d = benchmark1.to_dict()
    assert d["name"] == "benchmark1" and os.path.isabs(d["robots"][0]["urdf"])
    again = dcgplan.Scenario.from_dict(d)
    assert again == benchmark1 and again.name == benchmark1.name
    assert [r.joint_names for r in again.robots] == [r.joint_names for r in benchmark1.robots]
    # to_yaml: a scenario file that loads the same from any folder
    (tmp_path / "copy.yaml").write_text(benchmark1.to_yaml())
    assert dcgplan.load_scenario(tmp_path / "copy.yaml") == benchmark1
    # numpy arrays where lists are expected
    d["object"]["size"] = np.array([0.05, 0.05, 0.05])
    d["object"]["start_pose"]["position"] = np.array([-0.55, 0.55, 0.025])
    assert np.allclose(dcgplan.Scenario.from_dict(d).object["size"], 0.05)


def test_replace_changes_values_by_key_path_and_leaves_the_original(benchmark1):
    moved = benchmark1.replace({"goal.position_min": [0.45, 0.5, 0.0], "planner.time_limit": 7,
                                "robots[1].start": np.zeros(7)}, name="moved")
    assert moved.name == "moved" and moved.planner["time_limit"] == 7
    assert np.allclose(moved.goal["position_min"], [0.45, 0.5, 0.0]) and np.allclose(moved.robots[1].start, 0)
    assert moved != benchmark1 and benchmark1.name == "benchmark1" and benchmark1.planner["time_limit"] != 7
    with pytest.raises(IndexError, match="index 5 of a list of 2"):
        benchmark1.replace({"robots[5].start": [0] * 7})


def test_a_goal_with_an_orientation_round_trips_and_is_checked_like_a_file(benchmark1):
    assert "up_face" not in benchmark1.goal and "yaw_range" not in benchmark1.goal
    turned = benchmark1.replace({"goal.up_face": "-z", "goal.yaw_range": [1.0, 1.4]})
    assert turned.goal["up_face"] == "-z" and np.allclose(turned.goal["yaw_range"], [1.0, 1.4])
    assert dcgplan.Scenario.from_dict(turned.to_dict()) == turned and turned != benchmark1
    with pytest.raises(dcgplan.ScenarioError, match=r"goal.yaw_range\[1\]: the yaw range is empty"):
        benchmark1.replace({"goal.yaw_range": [1.0, 0.5]})
    with pytest.raises(dcgplan.ScenarioError, match="goal.up_face: must be one of"):
        benchmark1.replace({"goal.up_face": "top"})


def test_a_bad_scenario_dict_is_refused_with_key_paths(benchmark1):
    bad = benchmark1.to_dict()
    bad["robots"][0]["start"] = bad["robots"][0]["start"][:-1]
    with pytest.raises(dcgplan.ScenarioError) as caught:
        dcgplan.Scenario.from_dict(bad)
    assert str(caught.value).startswith("robots[0].start: "), str(caught.value)
    assert caught.value.diagnostics[0].line == 0 and caught.value.diagnostics[0].key == "robots[0].start"
    with pytest.raises(TypeError, match="must be a dict, not list"):
        dcgplan.Scenario.from_dict([1])
    bad = benchmark1.to_dict()
    bad["object"]["size"] = {1, 2, 3}
    with pytest.raises(TypeError, match="not set"):
        dcgplan.Scenario.from_dict(bad)


def test_a_robots_kinematics_from_python_agree_with_finite_differences(benchmark1):
    robot = benchmark1.robots[0]
    q = np.array(robot.start) + 0.1
    pose = robot.forward_kinematics(q)
    assert pose.shape == (4, 4) and np.allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3))
    assert np.allclose(robot.forward_kinematics(q, robot.tool_link), pose)
    J = robot.jacobian(q)
    assert J.shape == (6, len(robot.joint_names))
    h = 1e-6
    for j in range(len(q)):  # the linear rows against central differences of the position
        dq = np.zeros(len(q))
        dq[j] = h
        numeric = (robot.forward_kinematics(q + dq)[:3, 3] - robot.forward_kinematics(q - dq)[:3, 3]) / (2 * h)
        assert np.allclose(J[:3, j], numeric, atol=1e-6), (j, J[:3, j], numeric)
    # the base pose is applied: robot A stands at x = -0.55
    assert np.isclose(robot.forward_kinematics(np.zeros(len(q)), robot.link_names[0])[0, 3], -0.55)
    with pytest.raises(ValueError, match="has no link 'tcp'; its links are"):
        robot.forward_kinematics(q, "tcp")
    with pytest.raises(ValueError, match="q must have 7 values"):
        robot.jacobian(q[:3])


def test_a_robots_moving_fingers(benchmark1, source_dir, tmp_path):
    # Our arm with its fingers on prismatic joints, the right one mimicking the left.
    urdf = (source_dir / "scenarios" / "robots" / "iiwa14_gripper.urdf").read_text()
    limit = '<axis xyz="1 0 0"/><limit lower="-0.02" upper="0.01" velocity="0.1" effort="10"/>'
    for name, mimic in (("finger_left_mount", ""), ("finger_right_mount", '<mimic joint="finger_left_mount" multiplier="-1"/>')):
        fixed = f'<joint name="{name}" type="fixed">'
        assert fixed in urdf
        urdf = urdf.replace(fixed, f'<joint name="{name}" type="prismatic">{limit}{mimic}')
    (tmp_path / "moving.urdf").write_text(urdf)
    assert benchmark1.robots[0].gripper is None
    d = benchmark1.to_dict()
    for robot in d["robots"]:
        robot["urdf"] = str(tmp_path / "moving.urdf")
        robot["start"] = list(robot["start"]) + [0.01]
        robot["gripper"] = {"joints": ["finger_left_mount"], "open": 0.01}
    s = dcgplan.Scenario.from_dict(d)
    g = s.robots[0].gripper
    assert g["joints"] == ["finger_left_mount"] and np.allclose(g["open"], [0.01]) and g["closed"] == "contact"
    assert s.robots[0].joint_names[-1] == "finger_left_mount"
    d["robots"][0]["gripper"]["closed"] = -0.01
    assert np.allclose(dcgplan.Scenario.from_dict(d).robots[0].gripper["closed"], [-0.01])
    d["robots"][0]["gripper"]["open"] = 0.05
    with pytest.raises(dcgplan.ScenarioError) as caught:
        dcgplan.Scenario.from_dict(d)
    assert "robots[0].gripper.open: 0.05 is outside the limits of joint 'finger_left_mount'" in str(caught.value)
