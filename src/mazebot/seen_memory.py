"""Where the laser's beams passed in the last seconds: the safety governor's evidence that an
unknown map cell hides nothing.

A beam that returned at range r crossed free space up to r (the depth camera sees the surface
there, so nothing stood in front of it along that ray), even where the map still reads unknown
(a cell turns free only after several misses). `SeenMemory` keeps, on its own raster in the
odometry frame (side `size_m` around the odometry origin, `resolution_m` cells), the last time a
beam crossed each cell: every `stride`-th beam with a valid return, from the laser to one cell
short of the return, up to `reach_m` from the laser; and the cells wholly under the robot's disc
(nothing stands where the robot stood). Cells off the raster were never seen. Pure: time arrives
with each call.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from mazebot.msgs import LaserScan, Pose2D


@numba.njit(cache=True)
def _mark(
    seen_t: np.ndarray,
    origin_m: float,
    res_m: float,
    t_s: float,
    x_m: float,
    y_m: float,
    yaw_rad: float,
    angle_min_rad: float,
    angle_increment_rad: float,
    ranges: np.ndarray,
    range_min_m: float,
    range_max_m: float,
    stride: int,
    reach_m: float,
) -> None:  # pragma: no cover - compiled
    n = seen_t.shape[0]
    step = 0.5 * res_m
    for i in range(0, ranges.shape[0], stride):
        r = ranges[i]
        if not (math.isfinite(r) and range_min_m <= r <= range_max_m):
            continue
        a = yaw_rad + angle_min_rad + angle_increment_rad * i
        dx, dy = math.cos(a), math.sin(a)
        end = min(r - res_m, reach_m)  # one cell short of the return
        for k in range(int(end / step) + 1):
            s = k * step
            col = int(math.floor((x_m + dx * s - origin_m) / res_m))
            row = int(math.floor((y_m + dy * s - origin_m) / res_m))
            if 0 <= row < n and 0 <= col < n:
                seen_t[row, col] = t_s


@numba.njit(cache=True)
def _mark_disc(
    seen_t: np.ndarray,
    origin_m: float,
    res_m: float,
    t_s: float,
    x_m: float,
    y_m: float,
    radius_m: float,
) -> None:  # pragma: no cover - compiled
    n = seen_t.shape[0]
    inner = radius_m - res_m * math.sqrt(0.5)  # cells wholly inside the disc
    if inner <= 0.0:
        return
    c0 = int(math.floor((x_m - inner - origin_m) / res_m))
    r0 = int(math.floor((y_m - inner - origin_m) / res_m))
    k = int(math.ceil(2.0 * inner / res_m)) + 1
    for row in range(max(r0, 0), min(r0 + k + 1, n)):
        cy = origin_m + (row + 0.5) * res_m
        for col in range(max(c0, 0), min(c0 + k + 1, n)):
            cx = origin_m + (col + 0.5) * res_m
            if (cx - x_m) ** 2 + (cy - y_m) ** 2 <= inner * inner:
                seen_t[row, col] = t_s


class SeenMemory:
    def __init__(
        self, horizon_s: float, size_m: float, resolution_m: float, reach_m: float, stride: int
    ) -> None:
        self.horizon_s = horizon_s
        self.resolution_m = resolution_m
        self.reach_m = reach_m
        self.stride = stride
        n = max(1, int(math.ceil(size_m / resolution_m)))
        self.origin_m = -0.5 * n * resolution_m  # the same for x and y
        self.seen_t = np.full((n, n), -np.inf)

    def clear(self) -> None:
        self.seen_t[:] = -np.inf

    def mark(self, t_s: float, laser: Pose2D, scan: LaserScan) -> None:
        """Mark the cells the scan's beams crossed (`laser`: its pose in the odometry frame)."""
        ranges = scan.kernel_ranges
        _mark(
            self.seen_t, self.origin_m, self.resolution_m, float(t_s), laser.x_m, laser.y_m,
            laser.yaw_rad, scan.angle_min, scan.angle_increment, ranges, scan.range_min,
            scan.range_max, self.stride, self.reach_m,
        )  # fmt: skip

    def mark_footprint(self, t_s: float, x_m: float, y_m: float, radius_m: float) -> None:
        """Mark the cells wholly under the robot's disc: nothing stands where the robot stood."""
        _mark_disc(self.seen_t, self.origin_m, self.resolution_m, float(t_s), x_m, y_m, radius_m)

    def seen(self, x_m: float, y_m: float, t_s: float) -> bool:
        """Whether a beam crossed the cell holding the point within the horizon."""
        col = int(math.floor((x_m - self.origin_m) / self.resolution_m))
        row = int(math.floor((y_m - self.origin_m) / self.resolution_m))
        n = self.seen_t.shape[0]
        if not (0 <= row < n and 0 <= col < n):
            return False
        return bool(self.seen_t[row, col] >= t_s - self.horizon_s)
