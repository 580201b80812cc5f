"""Map trust: a scan that fits the map is trusted; one that puts walls in mapped free space
makes the pose suspect, then lost; unknown cells say nothing."""

from __future__ import annotations

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.mapping.trust import MapTrust, contradicting_share
from mazebot.msgs import Pose2D
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()
RC = CFG.recovery
MOUNT = CFG.laser.mount_x_m


def room(fill: int = FREE) -> OccupancyGrid:
    """A 6 × 6 m map around the origin: a wall along x = 2 m, `fill` elsewhere."""
    res, n = 0.05, 120
    data = np.full((n, n), fill, dtype=np.int8)
    xs = -3.0 + (np.arange(n) + 0.5) * res
    data[:, (xs > 2.0) & (xs < 2.1)] = OCCUPIED
    return OccupancyGrid(res, -3.0, -3.0, data)


def wall_scan(t_s: float, x_wall_m: float):
    """The scan from the origin, heading +x, of a wall at x = x_wall_m."""
    c = CFG.laser
    a = c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams)
    return scan_from_config(c, t_s, (x_wall_m - MOUNT) / np.cos(a))


def test_a_scan_that_fits_the_map_contradicts_nothing() -> None:
    share, n = contradicting_share(wall_scan(0.0, 2.02), Pose2D(), MOUNT, room(), RC)
    assert share == 0.0 and n > 100


def test_walls_where_the_map_is_free_contradict_it() -> None:
    share, _ = contradicting_share(wall_scan(0.0, 1.4), Pose2D(), MOUNT, room(), RC)
    assert share > 0.95


def test_unknown_cells_are_not_judged() -> None:
    share, n = contradicting_share(wall_scan(0.0, 1.4), Pose2D(), MOUNT, room(UNKNOWN), RC)
    assert (share, n) == (0.0, 0)


def test_suspect_at_once_lost_after_trust_lost_s_and_cleared_by_a_good_scan() -> None:
    trust = MapTrust(RC, MOUNT)
    grid = room()
    assert trust.update(0.0, wall_scan(0.0, 2.02), Pose2D(), grid).state == "ok"
    assert trust.update(0.1, wall_scan(0.1, 1.4), Pose2D(), grid).state == "suspect"
    assert trust.update(0.1 + RC.trust_lost_s / 2, None, Pose2D(), grid).state == "suspect"
    assert trust.update(0.2, wall_scan(0.2, 2.02), Pose2D(), grid).state == "ok"
    trust.update(1.0, wall_scan(1.0, 1.4), Pose2D(), grid)
    lost = trust.update(1.0 + RC.trust_lost_s, wall_scan(3.0, 1.4), Pose2D(), grid)
    assert lost.state == "lost" and "the map is lost" in lost.reason and "%" in lost.reason
