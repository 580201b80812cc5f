"""Helpers of the real-ROS tests: free ports, processes in their own sessions, waiting."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

MAZEBOT = [sys.executable, "-m", "mazebot"]
SYSTEM_PYTHON = "/usr/bin/python3"  # Debian's: rospy, tf2_ros and rosbag are built for it


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Procs:
    """Processes a test starts, each in its own session, logging to a file; all stopped at the end."""

    def __init__(self, env: dict[str, str], logs: Path) -> None:
        self.env, self.logs, self.procs = env, logs, {}
        logs.mkdir(parents=True, exist_ok=True)

    def start(self, name: str, cmd: list[str], **env: str) -> subprocess.Popen:
        log = open(self.logs / f"{name}.log", "w")  # noqa: SIM115 - closed with the process
        p = subprocess.Popen(cmd, env={**self.env, **env}, stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True, text=True)  # fmt: skip
        self.procs[name] = (p, log)
        return p

    def interrupt(self, name: str, timeout_s: float = 60) -> int:
        """Ctrl-C a process (its whole session) and wait for it."""
        p, _log = self.procs[name]
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
        try:
            return p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            return p.wait()

    def log(self, name: str) -> str:
        return (self.logs / f"{name}.log").read_text(errors="replace")

    def stop_all(self) -> None:
        for name, (p, log) in self.procs.items():
            if p.poll() is None:
                self.interrupt(name, 20)
            log.close()


def wait_for(pred, timeout_s: float, what: str, poll_s: float = 0.2) -> None:
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        if pred():
            return
        time.sleep(poll_s)
    pytest.fail(f"timed out after {timeout_s:.0f} s waiting for {what}")
