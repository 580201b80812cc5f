"""Angle wrapping: one definition for floats, arrays and compiled kernels."""

from __future__ import annotations

import math

import numpy as np

from mazebot.angles import wrap_angle, wrap_positive
from mazebot.msgs import Pose2D
from mazebot.sim.odometry import wrap_angle_nb


def test_wrap_ranges_for_floats_arrays_and_kernels() -> None:
    a = np.array([-7.0, -math.pi, -1.0, 0.0, 1.0, math.pi, 7.0, 100.0])
    w = wrap_angle(a)
    assert np.all((w >= -math.pi) & (w < math.pi))
    assert np.allclose(np.cos(w), np.cos(a)) and np.allclose(np.sin(w), np.sin(a))
    assert wrap_angle(math.pi) == -math.pi
    assert [wrap_angle_nb(float(x)) for x in a] == [wrap_angle(float(x)) for x in a]
    p = wrap_positive(a)
    assert np.all((p >= 0) & (p < 2 * math.pi)) and np.allclose(np.sin(p), np.sin(a))


def test_a_pose_ahead_keeps_the_heading_unwrapped_and_moves_along_it() -> None:
    p = Pose2D(1.0, 2.0, math.pi / 2)
    q = p.ahead(-0.087)  # the laser mount behind the base centre
    assert q.yaw_rad == p.yaw_rad
    assert (q.x_m, q.y_m) == (1.0 + math.cos(p.yaw_rad) * -0.087, 2.0 - 0.087)
    big = Pose2D(0.0, 0.0, 7.0)  # not re-wrapped, unlike compose
    assert big.ahead(1.0).yaw_rad == 7.0
    assert big.compose(Pose2D(1.0, 0.0, 0.0)).yaw_rad != 7.0
