"""NaN beams: believed "too close" when nothing before says otherwise (a wall that came near,
a beam new to the view, the first scan); a burst over beams that saw far walls a scan ago is
a sensor fault and reads +inf (no return) for the governor."""

from __future__ import annotations

import math

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.msgs import Pose2D
from mazebot.nan_bursts import NanBursts
from mazebot.sim.laser import scan_from_config

LASER = MazebotConfig().laser
N = LASER.beams


def scan(r: np.ndarray, t_s: float = 0.0):
    return scan_from_config(LASER, t_s, r)


def test_the_first_scan_is_believed_whole() -> None:
    r = np.full(N, 2.0)
    r[200:300] = np.nan
    out = NanBursts().filter(scan(r), Pose2D())
    assert np.isnan(np.asarray(out.ranges)[200:300]).all()


def test_a_burst_over_far_walls_is_no_return_and_stays_so_while_it_lasts() -> None:
    nb = NanBursts()
    nb.filter(scan(np.full(N, 2.0)), Pose2D())
    burst = np.full(N, 2.0)
    burst[200:400] = np.nan
    for k in (1, 2, 3):  # three scans of the burst
        out = np.asarray(nb.filter(scan(burst, 0.1 * k), Pose2D()).ranges)
        assert np.isinf(out[210:390]).all() and np.isfinite(out[:200]).all()
    # beams at the burst's edge next to a near return stay NaN
    nb = NanBursts()
    near = np.full(N, 2.0)
    near[395:405] = 0.5  # a wall corner just over range_min
    nb.filter(scan(near), Pose2D())
    out = np.asarray(nb.filter(scan(burst), Pose2D()).ranges)
    assert np.isnan(out[395:400]).all() and np.isinf(out[200:350]).all()


def test_a_wall_that_came_under_range_min_is_believed_near() -> None:
    nb = NanBursts()
    nb.filter(scan(np.full(N, 0.55)), Pose2D())  # facing a wall 0.55 m off, driving at it
    out = np.asarray(nb.filter(scan(np.full(N, np.nan), 0.1), Pose2D(0.1, 0.0, 0.0)).ranges)
    assert np.isnan(out).all()


def test_beams_new_to_the_view_after_a_turn_are_believed_near() -> None:
    nb = NanBursts()
    nb.filter(scan(np.full(N, 2.0)), Pose2D())
    turned = math.radians(10.0)  # turned left: the leftmost 10° were not in the last view
    r = np.full(N, np.nan)
    out = np.asarray(nb.filter(scan(r, 0.1), Pose2D(0.0, 0.0, turned)).ranges)
    new = LASER.angle_min_rad + LASER.angle_increment_rad * np.arange(N) + turned > (
        LASER.angle_min_rad + LASER.angle_increment_rad * (N - 1)
    )
    assert new.sum() > 50 and np.isnan(out[new]).all() and np.isinf(out[~new][:-30]).all()
