"""Shared fixtures: where the shared material (course worlds, public SLAM logs) lives.

The material is not part of the clone (README, "Test data"). Every test that needs it asks for
the `shared_dir` fixture (or `shared_file`), which skips it with one line naming MAZEBOT_SHARED
when the folder is absent; such tests also carry the `shared` marker (`-m "not shared"`).
Setting MAZEBOT_SHARED makes the material required: a missing folder or file then fails.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_ENV = "MAZEBOT_SHARED"
SHARED_FIXTURES = {"shared_dir", "shared_file", "gazebo_worlds"}


def shared_path() -> Path:
    env = os.environ.get(SHARED_ENV)
    return Path(env) if env else (REPO.parent / "shared")


def _missing(what: Path) -> None:
    """Skip (material not asked for) or fail (MAZEBOT_SHARED set): one line either way."""
    if os.environ.get(SHARED_ENV):
        pytest.fail(f"{what} not found; {SHARED_ENV}={os.environ[SHARED_ENV]} must hold it")
    pytest.skip(f"needs the shared test data (not at {what}); set {SHARED_ENV}=DIR to run it")


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    p = shared_path()
    if not p.is_dir():
        _missing(p)
    return p


@pytest.fixture(scope="session")
def shared_file(shared_dir: Path) -> Callable[[str], Path]:
    """`shared_file("data/slam/intel.bag")`: the path, or a one-line skip when it is absent."""

    def get(rel: str) -> Path:
        p = shared_dir / rel
        if not p.is_file():
            _missing(p)
        return p

    return get


@pytest.fixture(scope="session")
def gazebo_worlds(shared_dir: Path) -> list[Path]:
    worlds = sorted((shared_dir / "worlds" / "gazebo").glob("*.world"))
    if not worlds:
        _missing(shared_dir / "worlds" / "gazebo" / "*.world")
    return worlds


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", f"shared: needs the shared test data ({SHARED_ENV}, default ../shared)"
    )


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if SHARED_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.shared)
