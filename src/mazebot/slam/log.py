"""A recorded sensor log (scans + odometry) as the SLAM filter consumes it.

`RecordedLog` is what the readers in `mazebot.record` (ROS bags, CARMEN logs) return: the laser
scans in stamp order, the odometry as arrays (stamp, x, y, yaw in the odom frame), the laser's
pose on the base when the log carries it, and the warnings the reader raised (sensor faults
it handled on purpose). `odometry_at` interpolates the odometry at any stamp; it never extrapolates
beyond the recorded span (it holds the first/last pose) and reports stamps that fall into gaps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mazebot.angles import wrap_angle
from mazebot.msgs import LaserScan, Pose2D


@dataclass(frozen=True, slots=True, eq=False)
class RecordedLog:
    """Scans and odometry of one log; odometry arrays are sorted by stamp and not mutated."""

    source: str
    scans: tuple[LaserScan, ...]
    odom_stamps_s: np.ndarray
    odom_xyyaw: np.ndarray  # shape (n, 3): x_m, y_m, yaw_rad (odom frame)
    laser_pose: Pose2D | None = None  # laser in the base frame, when the log has it
    warnings: tuple[str, ...] = field(default_factory=tuple)


@dataclass(frozen=True, slots=True)
class OdometryLookup:
    """Odometry interpolated at a list of stamps (see `odometry_at`)."""

    xyyaw: np.ndarray  # (n, 3)
    gap_s: np.ndarray  # (n,) length of the odometry interval each stamp falls into (0 on a sample)


def odometry_at(log: RecordedLog, stamps_s: np.ndarray) -> OdometryLookup:
    """Linearly interpolate x, y and the unwrapped yaw at each stamp.

    Stamps before the first or after the last odometry message take the end pose; their
    `gap_s` is their distance to the recorded span, so callers can warn about them.
    """
    t = log.odom_stamps_s
    q = np.asarray(stamps_s, dtype=np.float64)
    n = len(t)
    if n == 0:
        return OdometryLookup(np.zeros((len(q), 3)), np.full(len(q), np.inf))
    yaw = np.unwrap(log.odom_xyyaw[:, 2])
    x = np.interp(q, t, log.odom_xyyaw[:, 0])
    y = np.interp(q, t, log.odom_xyyaw[:, 1])
    a = np.interp(q, t, yaw)
    a = wrap_angle(a)
    idx = np.searchsorted(t, q)
    lo = t[np.clip(idx - 1, 0, n - 1)]
    hi = t[np.clip(idx, 0, n - 1)]
    gap = np.where(idx <= 0, t[0] - q, np.where(idx >= n, q - t[-1], hi - lo))
    gap = np.where(hi == q, 0.0, gap)  # a stamp on a sample needs no interpolation
    return OdometryLookup(np.stack([x, y, a], axis=1), np.maximum(gap, 0.0))
