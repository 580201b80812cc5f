"""Angle wrapping, written once, for Python floats, numpy arrays and compiled kernels.

`wrap_angle` maps to [-π, π) (every heading and heading difference in mazebot);
`wrap_positive` to [0, 2π) (the report's yaw convention in the `grid` strategy). The same
expressions work element-wise on numpy arrays; numba kernels use `wrap_angle` compiled
(`mazebot.sim.odometry.wrap_angle_nb`: same source, same floating-point result), so this module
stays free of numba and cheap to import.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

TWO_PI = 2.0 * math.pi
A = TypeVar("A", float, np.ndarray)


def wrap_angle(a_rad: A) -> A:
    """Wrap an angle (a float or an array of them) to [-π, π)."""
    return (a_rad + math.pi) % TWO_PI - math.pi


def wrap_positive(a_rad: A) -> A:
    """Wrap an angle (a float or an array of them) to [0, 2π)."""
    return a_rad % TWO_PI
