"""Fixtures of the real-component tests: a real roscore on a free port, and the processes a
test starts against it (stopped at the end, logs kept in the test's folder)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from ros_helpers import Procs, free_port


@pytest.fixture()
def roscore(tmp_path: Path) -> Iterator[dict[str, str]]:
    """A roscore of its own; yields the environment that points ROS programs at it."""
    port = free_port()
    env = {**os.environ, "ROS_MASTER_URI": f"http://127.0.0.1:{port}", "ROS_HOME": str(tmp_path),
           "ROS_IP": "127.0.0.1", "PYTHONUNBUFFERED": "1", "NUMBA_NUM_THREADS": "1"}  # fmt: skip
    env.pop("DISPLAY", None)
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    deadline = time.time() + 30
    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.2)
    else:
        core.kill()
        pytest.fail("roscore did not start")
    time.sleep(1.0)  # the master answers before rosout is up
    yield env
    os.killpg(core.pid, signal.SIGINT)
    try:
        core.wait(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(core.pid, signal.SIGKILL)


@pytest.fixture()
def procs(roscore: dict[str, str], tmp_path: Path) -> Iterator[Procs]:
    ps = Procs(roscore, tmp_path / "logs")
    yield ps
    ps.stop_all()


@pytest.fixture()
def intel_bag() -> Path:
    """The shared Intel Research Lab bag; the test skips, naming it, when it is absent."""
    root = Path(__file__).resolve().parents[2].parent / "shared"
    bag = Path(os.environ.get("MAZEBOT_SHARED", root)) / "data" / "slam" / "intel.bag"
    if not bag.is_file():
        pytest.skip(f"needs the shared Intel Research Lab bag at {bag} (set MAZEBOT_SHARED)")
    return bag
