"""Fixtures for the dashboard tests: a live server on a free port."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from mazebot.monitor.live import LiveServer


@pytest.fixture
def live() -> Iterator[LiveServer]:
    """A started live server on a free port that publishes every frame (no rate cap)."""
    srv = LiveServer("127.0.0.1", 0, max_rate_hz=0).start()
    yield srv
    srv.stop()
