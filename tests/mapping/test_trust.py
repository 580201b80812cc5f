"""Map trust: a scan that fits the map is trusted; one that puts walls in mapped free space
makes the pose suspect, then lost; unknown cells say nothing."""

from __future__ import annotations

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.mapping.trust import MapTrust, contradicting_share, judge_scan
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
    # the suspicion clears on the first good scan; the doubt under it only trust_doubt_hold_s
    # after the last doubtful scan
    assert trust.update(0.2, wall_scan(0.2, 2.02), Pose2D(), grid).state == "doubt"
    hold = 0.1 + RC.trust_doubt_hold_s
    assert trust.update(hold - 0.05, wall_scan(0.6, 2.02), Pose2D(), grid).state == "doubt"
    assert trust.update(hold + 0.05, wall_scan(0.6, 2.02), Pose2D(), grid).state == "ok"
    trust.update(1.0, wall_scan(1.0, 1.4), Pose2D(), grid)
    lost = trust.update(1.0 + RC.trust_lost_s, wall_scan(3.0, 1.4), Pose2D(), grid)
    assert lost.state == "lost" and "the map is lost" in lost.reason and "%" in lost.reason


def corridor_behind_unknown_ahead() -> OccupancyGrid:
    """What the robot mapped before it was picked up: free space around the origin bounded by
    a wall along x = 0.6 m, and nothing known beyond it (x > 0.65 m is unknown)."""
    res, n = 0.05, 120
    data = np.full((n, n), UNKNOWN, dtype=np.int8)
    xs = -3.0 + (np.arange(n) + 0.5) * res
    data[:, xs < 0.6] = FREE
    data[:, (xs > 0.6) & (xs < 0.65)] = OCCUPIED
    return OccupancyGrid(res, -3.0, -3.0, data)


def test_returns_ending_on_unknown_beyond_a_mapped_wall_are_seen_through_it() -> None:
    # put down facing open space: every return ends on unknown cells (nothing on mapped free
    # space to contradict), but each ray runs through the mapped wall at 0.6 m to get there
    grid = corridor_behind_unknown_ahead()
    scan = wall_scan(0.0, 1.6)
    share, judged = contradicting_share(scan, Pose2D(), MOUNT, grid, RC)
    assert (share, judged) == (0.0, 0)  # the old check sees nothing
    v = judge_scan(scan, Pose2D(), MOUNT, grid, RC)
    assert v.through > 100 and v.through == v.judged_any and v.doubt_share == 1.0
    # the same returns ending at the wall (the pose right) see through nothing
    ok = judge_scan(wall_scan(0.0, 0.61), Pose2D(), MOUNT, grid, RC)
    assert ok.through == 0 and ok.judged > 100 and ok.doubt_share == 0.0


def test_a_ray_ending_just_behind_a_wall_is_not_seen_through_it() -> None:
    # within trust_through_margin_m of the end a wall cell is the wall the beam ends on
    grid = corridor_behind_unknown_ahead()
    v = judge_scan(wall_scan(0.0, 0.6 + 0.8 * RC.trust_through_margin_m), Pose2D(), MOUNT, grid, RC)
    assert v.through == 0


def test_doubt_comes_from_a_few_returns_that_are_not_enough_for_suspicion() -> None:
    # a wall at 1.4 m seen by only a few beams (the rest see the wall at 2 m, as mapped): too
    # few for `suspect`, enough for the cheap doubt
    c = CFG.laser
    a = c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams)
    ranges = (2.02 - MOUNT) / np.cos(a)
    few = slice(0, 4 * 12)  # every 4th beam is judged: 12 of 160, 7.5 %
    ranges[few] = (1.4 - MOUNT) / np.cos(a[few])
    trust = MapTrust(RC, MOUNT)
    rep = trust.update(0.0, scan_from_config(c, 0.0, ranges), Pose2D(), room())
    assert rep.state == "doubt" and rep.contradicting_frac < RC.trust_suspect_frac
    assert "returns on mapped free space" in rep.reason
    # it holds for trust_doubt_hold_s without another doubtful scan (no scan at all), then ends
    assert trust.update(RC.trust_doubt_hold_s - 0.1, None, Pose2D(), room()).state == "doubt"
    assert trust.update(RC.trust_doubt_hold_s + 0.1, None, Pose2D(), room()).state == "ok"


def test_agreeing_scans_between_doubtful_ones_do_not_end_the_doubt() -> None:
    # (a kidnap along a corridor: most scans fit the map, walls alike further on)
    grid = corridor_behind_unknown_ahead()
    trust = MapTrust(RC, MOUNT)
    assert trust.update(0.0, wall_scan(0.0, 1.6), Pose2D(), grid).state == "doubt"
    for t in np.arange(0.1, RC.trust_doubt_hold_s - 0.05, 0.1):
        assert trust.update(float(t), wall_scan(float(t), 0.61), Pose2D(), grid).state == "doubt"
    assert (
        trust.update(RC.trust_doubt_hold_s + 0.05, wall_scan(2.0, 0.61), Pose2D(), grid).state
        == "ok"
    )
    # seen through walls only: doubt, never suspect — the expensive verdict needs returns on
    # mapped free space
    for t in np.arange(1.0, 1.0 + 2 * RC.trust_lost_s, 0.1):
        assert trust.update(float(t), wall_scan(float(t), 1.6), Pose2D(), grid).state == "doubt"


def half_fitting_view() -> tuple[OccupancyGrid, np.ndarray]:
    """A kidnap to a place whose view half fits the map: the map is free up to a wall along
    x = 2 m and unknown beyond; the scan's first 10 % of judged beams end on mapped free space
    (a wall at 1.4 m), the next 30 % run through the mapped wall to end beyond it (3 m), the
    rest end on the mapped wall."""
    res, n = 0.05, 120
    data = np.full((n, n), UNKNOWN, dtype=np.int8)
    xs = -3.0 + (np.arange(n) + 0.5) * res
    data[:, xs < 2.0] = FREE
    data[:, (xs > 2.0) & (xs < 2.1)] = OCCUPIED
    c = CFG.laser
    a = c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams)
    x_end = np.full(c.beams, 2.02)
    x_end[: c.beams // 10] = 1.4
    x_end[c.beams // 10 : 4 * c.beams // 10] = 3.0
    return OccupancyGrid(res, -3.0, -3.0, data), (x_end - MOUNT) / np.cos(a)


def test_few_returns_on_free_space_with_many_seen_through_walls_make_the_pose_suspect() -> None:
    grid, ranges = half_fitting_view()
    scan = scan_from_config(CFG.laser, 0.0, ranges)
    v = judge_scan(scan, Pose2D(), MOUNT, grid, RC)
    # on free space alone it would never be suspect; with the returns seen through walls it is
    assert RC.trust_suspect_mixed_on_free <= v.on_free_share < RC.trust_suspect_frac
    assert v.doubt_share >= RC.trust_suspect_mixed_frac
    trust = MapTrust(RC, MOUNT)
    assert trust.update(0.0, scan, Pose2D(), grid).state == "suspect"
    rep = trust.update(RC.trust_lost_s, scan_from_config(CFG.laser, 2.0, ranges), Pose2D(), grid)
    assert rep.state == "lost" and "seen through walls" in rep.reason
    # a scan that fits the map clears it
    assert trust.update(2.1, wall_scan(2.1, 2.02), Pose2D(), grid).state == "doubt"


def test_returns_on_free_space_below_the_bar_without_walls_seen_through_are_only_doubt() -> None:
    # random maze 17, fault-free: 28 % on mapped free space at a right pose (a map wrong there),
    # nothing seen through a wall — mixed evidence needs the walls seen through
    c = CFG.laser
    a = c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams)
    x_end = np.full(c.beams, 2.02)
    x_end[: 28 * c.beams // 100] = 1.4
    scan = scan_from_config(c, 0.0, (x_end - MOUNT) / np.cos(a))
    v = judge_scan(scan, Pose2D(), MOUNT, room(), RC)
    assert RC.trust_suspect_mixed_on_free < v.on_free_share < RC.trust_suspect_frac
    assert v.through == 0
    trust = MapTrust(RC, MOUNT)
    for t in np.arange(0.0, 2 * RC.trust_lost_s, 0.1):
        assert trust.update(float(t), scan, Pose2D(), room()).state == "doubt"
