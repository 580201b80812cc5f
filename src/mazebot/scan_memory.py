"""A short memory of scan returns in the odometry frame, for the safety governor.

Points older than `horizon_s` are forgotten. Storage is one circular buffer that grows (doubling)
only when it would overwrite points still inside the horizon, so a 10 Hz or a 30 Hz laser both
fit; the nearest-point query is one compiled pass over the buffer, with no per-tick copying.
Pure: time arrives with each call.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True)
def _min_dist(
    pts: np.ndarray, t: np.ndarray, t_min: float, x: float, y: float
) -> float:  # pragma: no cover
    best = math.inf
    for i in range(pts.shape[0]):
        if t[i] >= t_min:
            dx, dy = pts[i, 0] - x, pts[i, 1] - y
            d = dx * dx + dy * dy
            if d < best:
                best = d
    return math.sqrt(best)


class ScanMemory:
    def __init__(self, horizon_s: float, capacity: int = 8192) -> None:
        self.horizon_s = horizon_s
        self.pts = np.zeros((capacity, 2))
        self.t = np.full(capacity, -np.inf)
        self.head = 0

    def clear(self) -> None:
        self.t[:] = -np.inf
        self.head = 0

    def add(self, t_s: float, points: np.ndarray) -> None:
        """Remember points (shape (n, 2), odometry frame) seen at `t_s`."""
        n = len(points)
        if n == 0:
            return
        while n > len(self.t) or self._would_overwrite_live(n, t_s):
            self._grow()
        idx = (self.head + np.arange(n)) % len(self.t)
        self.pts[idx] = points
        self.t[idx] = t_s
        self.head = int((self.head + n) % len(self.t))

    def nearest_m(self, x_m: float, y_m: float, t_s: float) -> float:
        """Distance from a point to the nearest remembered return (inf when none)."""
        return float(_min_dist(self.pts, self.t, t_s - self.horizon_s, x_m, y_m))

    def _would_overwrite_live(self, n: int, t_s: float) -> bool:
        idx = (self.head + np.arange(n)) % len(self.t)
        return bool(np.any(self.t[idx] >= t_s - self.horizon_s))

    def _grow(self) -> None:
        order = np.roll(np.arange(len(self.t)), -self.head)  # oldest first
        cap = 2 * len(self.t)
        pts, t = np.zeros((cap, 2)), np.full(cap, -np.inf)
        pts[: len(order)], t[: len(order)] = self.pts[order], self.t[order]
        self.head = len(order)
        self.pts, self.t = pts, t
