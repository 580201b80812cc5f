"""Fixtures of the SLAM tests (the synthetic world lives in slam_synth.py)."""

from __future__ import annotations

import pytest
from slam_synth import make_log

from mazebot.msgs import Pose2D
from mazebot.slam.log import RecordedLog


@pytest.fixture(scope="session")
def synthetic_log() -> tuple[RecordedLog, list[Pose2D]]:
    return make_log()
