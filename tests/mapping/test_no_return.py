"""A no-return (+inf) beam is not believed through a wall the map holds; elsewhere it stays."""

from __future__ import annotations

import math

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.mapping.grid import FREE, OCCUPIED, OccupancyGrid
from mazebot.mapping.no_return import believable
from mazebot.msgs import Pose2D
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()
MOUNT = CFG.laser.mount_x_m


def room() -> OccupancyGrid:
    """A 6 × 6 m free map around the origin with a wall along x = 2 m."""
    res, n = 0.05, 120
    data = np.full((n, n), FREE, dtype=np.int8)
    xs = -3.0 + (np.arange(n) + 0.5) * res
    data[:, (xs > 2.0) & (xs < 2.1)] = OCCUPIED
    return OccupancyGrid(res, -3.0, -3.0, data)


def burst_scan() -> np.ndarray:
    r = np.full(CFG.laser.beams, 1.5)
    r[100:300] = np.inf  # a +inf burst over a third of the beams
    return r


def test_a_no_return_toward_a_mapped_wall_is_not_believed() -> None:
    scan = scan_from_config(CFG.laser, 0.0, burst_scan())
    out = believable(scan, Pose2D(), MOUNT, room())  # facing the wall
    r = np.asarray(out.ranges)
    assert np.isnan(r[100:300]).all()
    assert np.array_equal(r[:100], burst_scan()[:100]) and np.isfinite(r[300:]).all()


def test_a_no_return_where_the_map_has_no_wall_stays_a_no_return() -> None:
    scan = scan_from_config(CFG.laser, 0.0, burst_scan())
    out = believable(scan, Pose2D(0.0, 0.0, math.pi), MOUNT, room())  # facing away from it
    assert out is scan
    assert np.isinf(np.asarray(out.ranges)[100:300]).all()
