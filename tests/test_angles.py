"""Angle wrapping: one definition for floats, arrays and compiled kernels."""

from __future__ import annotations

import math

import numpy as np

from mazebot.angles import wrap_angle, wrap_positive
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
