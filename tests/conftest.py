"""Shared fixtures: where the shared material (worlds, SLAM logs) lives."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def shared_path() -> Path:
    env = os.environ.get("MAZEBOT_SHARED")
    return Path(env) if env else (REPO.parent / "shared")


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    p = shared_path()
    if not p.is_dir():
        pytest.fail(f"shared material not found at {p}; set MAZEBOT_SHARED")
    return p


@pytest.fixture(scope="session")
def gazebo_worlds(shared_dir: Path) -> list[Path]:
    return sorted((shared_dir / "worlds" / "gazebo").glob("*.world"))
