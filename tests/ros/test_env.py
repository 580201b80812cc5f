"""`wait_for_master` gives up on time with one line naming ROS_MASTER_URI (no master running)."""

from __future__ import annotations

import re
import socket
import time

import pytest

from mazebot.ros.env import RosMasterUnreachable, wait_for_master


def test_no_master_is_one_line_after_the_timeout(monkeypatch: pytest.MonkeyPatch) -> None:
    with socket.socket() as s:  # a port where nothing listens
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setenv("ROS_MASTER_URI", f"http://127.0.0.1:{port}")
    t0 = time.monotonic()
    with pytest.raises(RosMasterUnreachable) as info:
        wait_for_master(timeout_s=1.0, poll_s=0.1)
    waited = time.monotonic() - t0
    assert 1.0 <= waited < 15.0  # the timeout, not rospy's endless retry
    msg = str(info.value)
    assert "\n" not in msg and f"ROS_MASTER_URI=http://127.0.0.1:{port}" in msg and "roscore" in msg


def test_argv_master_wins_over_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_MASTER_URI", "http://127.0.0.1:1")
    with pytest.raises(RosMasterUnreachable, match=re.escape("ROS_MASTER_URI=http://127.0.0.1:2")):
        wait_for_master(["mazebot", "__master:=http://127.0.0.1:2"], timeout_s=0.2, poll_s=0.1)
