"""Fixtures of the Python module's tests: paths, and one plan of benchmark 1 shared by the tests
that look at a solved result (planning takes about a second)."""
import os
import pathlib
import threading
import time

import pytest

import dcgplan

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


def pytest_sessionstart(session):
    # The module under test is the build tree's, not one installed elsewhere.
    module_dir = os.environ.get("DCGPLAN_PYTHON_MODULE_DIR")
    if module_dir:
        assert pathlib.Path(dcgplan.__file__).parent == pathlib.Path(module_dir), dcgplan.__file__


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def benchmark1(source_dir):
    return dcgplan.load_scenario(source_dir / "scenarios" / "benchmark1.yaml")


class Ticker:
    """A Python thread that records the time every few milliseconds: it can only run while the
    main thread does not hold the GIL."""

    def __init__(self):
        self.ticks = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.ticks.append(time.monotonic())
            time.sleep(0.005)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()


@pytest.fixture(scope="session")
def solved(benchmark1, tmp_path_factory):
    """benchmark 1 planned with one thread and seed 1, written to a file, while a Python thread
    ticks: (result, output path, ticks, plan start, plan end)."""
    output = tmp_path_factory.mktemp("solved") / "benchmark1.h5"
    with Ticker() as ticker:
        time.sleep(0.05)
        start = time.monotonic()
        result = dcgplan.plan(benchmark1, seed=1, threads=1, output=output)
        end = time.monotonic()
    return result, output, ticker.ticks, start, end
