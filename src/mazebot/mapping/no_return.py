"""A "no return" (+inf) does not pass through a wall the map holds.

By REP 117 a +inf beam means nothing within range, and the mappers clear free space along it
(`mazebot.slam.beams`). A beam can also come back empty off glass or a black surface, or in a
burst of a failing sensor (the `dropout` preset's +inf bursts): folded in, each such scan
clears a cone through the walls out to the range limit (random maze 3, seed 1 under
`dropout`: the walls torn open, false free 0.94, coverage stuck at 0.56 from 80 s on).
`believable` turns every +inf beam whose ray, from the laser at the pose given, crosses a
mapped wall within `range_max` into NaN (ignored) for the mapper; the governor still gets the
scan as it came. In an enclosed arena that is every +inf beam once the walls are mapped — as
it should be: nothing there is out of range.

Pure: no clock, no I/O.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mazebot.mapping.grid import OccupancyGrid
from mazebot.mapping.trust import crosses_wall
from mazebot.msgs import LaserScan, Pose2D


def believable(scan: LaserScan, pose: Pose2D, mount_x_m: float, grid: OccupancyGrid) -> LaserScan:
    """`scan` with its +inf beams that cross a mapped wall set to NaN (the same scan when none
    does)."""
    r = np.asarray(scan.ranges, dtype=np.float64)
    inf = np.flatnonzero(r == np.inf)
    if len(inf) == 0:
        return scan
    laser = pose.ahead(mount_x_m)
    ox, oy = laser.x_m, laser.y_m
    step = 0.5 * grid.resolution_m
    out = r.copy()
    for i in inf:
        a = pose.yaw_rad + scan.angle_min + scan.angle_increment * i
        if crosses_wall(
            ox, oy, math.cos(a), math.sin(a), scan.range_max, step, grid.data,
            grid.origin_x_m, grid.origin_y_m, grid.resolution_m,
        ):  # fmt: skip
            out[i] = np.nan
    if np.array_equal(out, r, equal_nan=True):
        return scan
    return dataclasses.replace(scan, ranges=out.astype(np.asarray(scan.ranges).dtype))
