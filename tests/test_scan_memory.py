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


# a 60° view of 641 beams along +x from the origin, as the Kinect's
INC = math.radians(60.0) / 640
BEAMS = (-math.radians(30.0), INC, 0.45, 10.0)
LASER = (0.0, 0.0, 0.0)


def _ranges(r: float) -> np.ndarray:
    return np.full(641, r)


def test_a_return_later_beams_pass_through_is_forgotten_a_real_one_stays() -> None:
    m = ScanMemory(horizon_s=30.0)
    ghost = np.array([[0.3, 0.0]])  # nearer than range_min now: the beams still pass it
    wall = np.array([[2.0, 0.5]])
    behind = np.array([[-3.0, 0.0]])  # outside the view: not seen, kept
    m.add(0.0, np.concatenate([ghost, wall, behind]))
    # the next scan: a wall 2 m ahead (x = 2), every beam ends on it (at 2/cos(angle))
    angles = BEAMS[0] + INC * np.arange(641)
    r = 2.0 / np.cos(angles)
    assert m.clear_seen_through(0.1, LASER, r, BEAMS, 0.10, 0.03) == 1
    assert m.nearest_m(0.3, 0.0, 0.1) == pytest.approx(math.hypot(1.7, 0.5))  # ghost gone
    assert m.nearest_m(2.0, 0.5, 0.1) == pytest.approx(0.0)  # the wall's return stays
    assert m.nearest_m(-3.0, 0.0, 0.1) == pytest.approx(0.0)  # the one behind stays


def test_a_return_stays_when_a_beam_beside_it_ends_on_it_or_measured_nothing() -> None:
    m = ScanMemory(horizon_s=30.0)
    m.add(0.0, np.array([[1.0, 0.0]]))
    r = _ranges(3.0)
    r[318:323] = 1.0  # the beams at the point still end on it: a real surface
    assert m.clear_seen_through(0.1, LASER, r, BEAMS, 0.10, 0.03) == 0
    r = _ranges(3.0)
    r[322] = np.nan  # one beam within 3 cm of it measured nothing (too close, or a fault)
    assert m.clear_seen_through(0.1, LASER, r, BEAMS, 0.10, 0.03) == 0
    r = _ranges(1.05)  # the returns end only 5 cm beyond it: within the margin (noise, drift)
    assert m.clear_seen_through(0.1, LASER, r, BEAMS, 0.10, 0.03) == 0
    assert m.nearest_m(1.0, 0.0, 0.1) == pytest.approx(0.0)
    r = _ranges(3.0)  # now every beam beside it passes through: forgotten
    assert m.clear_seen_through(0.1, LASER, r, BEAMS, 0.10, 0.03) == 1
    assert m.nearest_m(1.0, 0.0, 0.1) == math.inf


def test_clearing_is_in_the_memory_frame_and_keeps_growth_intact() -> None:
    m = ScanMemory(horizon_s=30.0, capacity=16)
    m.add(0.0, np.array([[0.0, 1.0]]))  # straight ahead of a laser at the origin facing +y
    for k in range(40):  # enough to grow the buffer several times
        m.add(0.1 * k, np.array([[5.0 + k, -5.0]]))
    up = (0.0, 0.0, math.pi / 2)
    assert m.clear_seen_through(4.0, up, _ranges(3.0), BEAMS, 0.10, 0.03) == 1
    assert m.nearest_m(0.0, 1.0, 4.0) == pytest.approx(math.hypot(5.0, 6.0))
    m.add(4.1, np.array([[0.0, 1.0]]))  # seen again later: remembered again
    assert m.nearest_m(0.0, 1.0, 4.1) == pytest.approx(0.0)
