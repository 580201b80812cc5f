"""Scan continuity: a scan that continues the last one (moved by the odometry between them)
lies on it; a robot moved without its odometry seeing it does not; a few changed or missing
returns (a ghost, a NaN burst) are not a move."""

from __future__ import annotations

import math

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.mapping.scan_jump import ScanContinuity
from mazebot.msgs import LaserScan, Pose2D
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()
RC = CFG.recovery
MOUNT = CFG.laser.mount_x_m


def corner_scan(pose: Pose2D, rng: np.random.Generator, t_s: float = 0.0) -> LaserScan:
    """The scan at `pose` (world frame) of a wall along x = 2 m ahead and one along y = 0.8 m
    to the left, with the simulator's range noise."""
    c = CFG.laser
    a = pose.yaw_rad + c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams)
    ox, oy = pose.x_m + MOUNT * math.cos(pose.yaw_rad), pose.y_m + MOUNT * math.sin(pose.yaw_rad)
    with np.errstate(divide="ignore"):
        to_x = np.where(np.cos(a) > 1e-9, (2.0 - ox) / np.cos(a), np.inf)
        to_y = np.where(np.sin(a) > 1e-9, (0.8 - oy) / np.sin(a), np.inf)
    r = np.minimum(to_x, to_y) + rng.normal(0.0, CFG.laser.noise_sigma_m, c.beams)
    return scan_from_config(c, t_s, r)


def continuity() -> ScanContinuity:
    return ScanContinuity(RC.trust_beam_stride, MOUNT, RC.jump_min_points)


def test_the_first_scan_has_nothing_to_continue() -> None:
    assert continuity().update(corner_scan(Pose2D(), np.random.default_rng(0)), Pose2D()) is None


def test_scans_that_continue_each_other_as_the_odometry_says_lie_on_each_other() -> None:
    rng, sc = np.random.default_rng(1), continuity()
    worst = 0.0
    for k in range(20):  # driving ahead and turning, the odometry exact
        p = Pose2D(0.02 * k, -0.01 * k, math.radians(1.5 * k))
        r = sc.update(corner_scan(p, rng), p)
        worst = max(worst, r or 0.0)
    assert 0.0 < worst < RC.jump_residual_m / 3


def test_moved_with_the_odometry_still_is_a_jump() -> None:
    facing = Pose2D(0.0, 0.0, 0.5)  # the corner: both walls in view
    for was, now in (
        (Pose2D(), Pose2D(0.17, 0.0, 0.0)),  # toward the wall ahead
        (facing, Pose2D(0.0, -0.15, 0.5)),  # sideways, away from the left wall
        (Pose2D(), Pose2D(0.0, 0.0, 0.2)),  # turned
    ):
        rng, sc = np.random.default_rng(2), continuity()
        sc.update(corner_scan(was, rng), was)
        r = sc.update(corner_scan(now, rng), was)  # the odometry did not see it
        assert r is not None and r > RC.jump_residual_m, now


def test_a_move_along_the_only_wall_in_view_is_not_seen() -> None:
    # the limitation, on purpose: facing the wall ahead, 0.15 m sideways changes little of it
    rng, sc = np.random.default_rng(2), continuity()
    sc.update(corner_scan(Pose2D(), rng), Pose2D())
    r = sc.update(corner_scan(Pose2D(0.0, -0.15, 0.0), rng), Pose2D())
    assert r is not None and r < RC.jump_residual_m


def test_a_ghost_or_a_nan_burst_is_not_a_jump() -> None:
    rng, sc = np.random.default_rng(3), continuity()
    sc.update(corner_scan(Pose2D(), rng), Pose2D())
    ghost = np.array(corner_scan(Pose2D(), rng).ranges)
    ghost[300:360] = 0.7  # a leg 0.7 m ahead over a tenth of the beams
    r = sc.update(scan_from_config(CFG.laser, 0.1, ghost), Pose2D())
    assert r is not None and r < RC.jump_residual_m / 3
    burst = np.array(corner_scan(Pose2D(), rng).ranges)
    burst[:320] = np.nan  # half the scan NaN
    r = sc.update(scan_from_config(CFG.laser, 0.2, burst), Pose2D())
    assert r is not None and r < RC.jump_residual_m / 3


def test_too_few_returns_in_view_are_not_judged() -> None:
    rng, sc = np.random.default_rng(4), continuity()
    sc.update(corner_scan(Pose2D(), rng), Pose2D())
    few = np.full(CFG.laser.beams, np.nan)
    few[:40] = 1.0  # 10 judged beams at stride 4
    assert sc.update(scan_from_config(CFG.laser, 0.1, few), Pose2D()) is None


def test_points_where_the_last_scan_had_a_burst_are_not_judged() -> None:
    # turning through a +inf burst over half of the last scan (dropout, random maze 7,
    # seed 1 read it as a 1.2 m move): only points where it had returns count
    rng, sc = np.random.default_rng(5), continuity()
    was = Pose2D(0.0, 0.0, 0.3)
    burst = np.array(corner_scan(was, rng).ranges)
    burst[:330] = np.inf  # half of it
    sc.update(scan_from_config(CFG.laser, 0.0, burst), was)
    now = Pose2D(0.0, 0.0, 0.15)  # turned right, into where the burst was
    r = sc.update(corner_scan(now, rng, 0.1), now)
    assert r is not None and r < RC.jump_residual_m / 3


def test_a_last_scan_with_too_few_returns_is_no_reference() -> None:
    # facing a wall under range_min (all NaN) but one beam: nothing to compare with
    rng, sc = np.random.default_rng(6), continuity()
    few = np.full(CFG.laser.beams, np.nan)
    few[0] = 3.6
    sc.update(scan_from_config(CFG.laser, 0.0, few), Pose2D())
    assert sc.update(corner_scan(Pose2D(), rng, 0.1), Pose2D()) is None
