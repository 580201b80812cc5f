"""The governor's scan memory: nearest remembered return, forgetting, growth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.scan_memory import ScanMemory


def test_nearest_and_forgetting() -> None:
    m = ScanMemory(horizon_s=30.0, capacity=4)
    assert m.nearest_m(0.0, 0.0, 0.0) == math.inf
    m.add(0.0, np.array([[1.0, 0.0]]))
    m.add(10.0, np.array([[3.0, 4.0]]))
    assert m.nearest_m(0.0, 0.0, 10.0) == pytest.approx(1.0)
    assert m.nearest_m(0.0, 0.0, 31.0) == pytest.approx(5.0)  # the first point is forgotten
    assert m.nearest_m(0.0, 0.0, 41.0) == math.inf


def test_grows_instead_of_overwriting_live_points() -> None:
    m = ScanMemory(horizon_s=30.0, capacity=4)
    for k in range(50):  # 50 scans × 3 points, all within the horizon
        m.add(0.1 * k, np.array([[10.0 + k, 0.0], [0.0, 10.0 + k], [-10.0 - k, 0.0]]))
    assert len(m.t) >= 150
    assert m.nearest_m(0.0, 0.0, 5.0) == pytest.approx(10.0)  # the very first points survived
    m.clear()
    assert m.nearest_m(0.0, 0.0, 5.0) == math.inf
