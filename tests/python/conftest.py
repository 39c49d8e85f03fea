"""Shared fixtures of the Python tests (run by ctest, see tests/CMakeLists.txt).

ctest sets PYTHONPATH to build/python and SILO_BINARY to build/bin/silo; the
tests compare the module with that command line.
"""

import json
import os
import subprocess
import threading
from pathlib import Path

import pytest

import silo

SOURCE_DIR = Path(os.environ.get("SILO_SOURCE_DIR", Path(__file__).resolve().parents[2]))


def silo_binary():
    return os.environ.get("SILO_BINARY", str(SOURCE_DIR / "build" / "bin" / "silo"))


class Cli:
    """Runs build/bin/silo."""

    def run(self, *args, check=True):
        result = subprocess.run([silo_binary(), *map(str, args)], capture_output=True, text=True)
        if check and result.returncode != 0:
            raise AssertionError(f"silo {' '.join(map(str, args))} failed: {result.stderr}")
        return result

    def json(self, *args, check=True):
        return json.loads(self.run(*args, check=check).stdout)

    def error(self, *args):
        """The one-line error message of a failing command, without the 'silo: ' prefix."""
        result = self.run(*args, check=False)
        assert result.returncode != 0, f"silo {' '.join(map(str, args))} succeeded"
        lines = result.stderr.strip().splitlines()
        assert lines and lines[-1].startswith("silo: "), result.stderr
        return lines[-1][len("silo: "):]


@pytest.fixture
def cli():
    return Cli()


@pytest.fixture(scope="module")
def small_deposit():
    """A small deposit (200 disks, width 10), shared by the tests of a module."""
    return silo.deposit(200, 10.0, seed=7)


def ticks_while(call):
    """How often another Python thread counts while `call()` runs: a call that holds the
    GIL lets it run only at the interpreter's switch interval, a call that releases it lets it
    count all the time (the GIL tests of test_interrupt.py and test_study.py)."""
    ticks = 0
    running, done = threading.Event(), threading.Event()

    def count():
        nonlocal ticks
        running.set()
        while not done.is_set():
            ticks += 1

    thread = threading.Thread(target=count)
    thread.start()
    running.wait()
    try:
        before = ticks
        call()
        return ticks - before
    finally:
        done.set()
        thread.join()


@pytest.fixture
def count_ticks():
    return ticks_while
