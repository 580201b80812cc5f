"""Re-localisation in a known map: a turn's scans from a pose the map does not expect are
found again when the room is distinctive, and refused when it is not (or there is no map)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.eval.truth import GroundTruth
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Pose2D
from mazebot.relocalise import Relocaliser
from mazebot.sim.geometry import WorldGeometry
from mazebot.sim.laser import Laser
from mazebot.world.model import Box, Cylinder, World

CFG = MazebotConfig()
START = Pose2D(0.6, 0.6, 0.0)


def room(*obstacles) -> World:
    return World(4.5, 3.2, tuple(obstacles), START, "t")


DISTINCT = room(
    Box(1.4, 2.5, 0.8, 0.3, 20.0),
    Box(3.4, 1.0, 0.6, 0.5),
    Cylinder(2.2, 2.0, 0.15),
)


def turn(world: World, at_world: Pose2D, anchor_odom: Pose2D, steps: int = 40):
    """(odometry pose, scan) of a full turn in place at `at_world`; the odometry starts at
    `anchor_odom` and sees only the turn."""
    laser = Laser(CFG.laser, WorldGeometry.from_world(world))
    rng = np.random.default_rng(1)
    out = []
    for k in range(steps + 1):
        d = 2 * math.pi * k / steps
        pose = Pose2D(at_world.x_m, at_world.y_m, at_world.yaw_rad + d)
        odom = anchor_odom.compose(Pose2D(0.0, 0.0, d))
        out.append((odom, laser.scan(pose, 0.1 * k, rng)))
    return out


def relocalise(world: World, true_world: Pose2D, believed_map: Pose2D, grid: OccupancyGrid):
    r = Relocaliser(CFG.recovery, CFG.laser.mount_x_m)
    odom0 = Pose2D(3.0, -1.0, 0.7)  # odometry has its own frame: only its motion counts
    r.start(0.0, odom0, believed_map, grid)
    scans = turn(world, true_world, odom0)
    for odom, scan in scans:
        r.add(scan, odom)
    assert r.gathered(100.0)
    return r.solve(scans[-1][0]), START.inverse().compose(true_world)


@pytest.mark.parametrize(
    ("offset", "turn_deg"), [((0.6, 0.3), 20.0), ((-0.8, 0.5), -30.0), ((0.0, -0.9), 170.0)]
)
def test_a_kidnapped_robot_is_found_again_in_a_distinctive_room(offset, turn_deg) -> None:
    grid = GroundTruth(DISTINCT, START).as_grid()
    true_world = Pose2D(1.9, 1.3, 0.4)
    true_map = START.inverse().compose(true_world)
    believed = Pose2D(
        true_map.x_m + offset[0],
        true_map.y_m + offset[1],
        true_map.yaw_rad + math.radians(turn_deg),
    )
    res, want = relocalise(DISTINCT, true_world, believed, grid)
    assert res.accepted, res.reason
    err = res.pose.relative_to(want)
    assert math.hypot(err.x_m, err.y_m) < 0.05
    assert abs(err.yaw_rad) < math.radians(2.0)
    assert res.score >= CFG.recovery.reloc_min_score
    assert res.runner_up < CFG.recovery.reloc_max_ambiguity * res.score


def test_a_featureless_corridor_is_ambiguous_and_refused() -> None:
    # two long walls 1 m apart, their ends out of the Kinect's reach: every pose along it fits
    corridor = World(24.0, 1.0, (), Pose2D(12.0, 0.5, 0.0), "c")
    grid = GroundTruth(corridor, corridor.start).as_grid(size_m=30.0)
    true_world = Pose2D(12.8, 0.5, 0.0)
    believed = Pose2D(0.1, 0.0, 0.1)  # the truth is 0.8 m ahead along the corridor
    r = Relocaliser(CFG.recovery, CFG.laser.mount_x_m)
    r.start(0.0, Pose2D(), believed, grid)
    for odom, scan in turn(corridor, true_world, Pose2D()):
        r.add(scan, odom)
    res = r.solve(Pose2D(0.0, 0.0, 2 * math.pi))
    assert not res.accepted
    assert "ambiguous" in res.reason or "score" in res.reason


def test_scans_of_another_room_are_refused_and_the_estimate_kept() -> None:
    grid = GroundTruth(DISTINCT, START).as_grid()
    other = room(Box(2.0, 2.0, 1.6, 0.2, 45.0))
    believed = Pose2D(1.0, 0.8, 0.3)
    res, _ = relocalise(other, Pose2D(1.0, 2.6, 0.0), believed, grid)
    assert not res.accepted
    assert res.pose.x_m == pytest.approx(believed.x_m) and res.pose.y_m == pytest.approx(0.8)


def test_no_map_or_no_returns_is_refused_with_the_reason() -> None:
    empty = OccupancyGrid(0.05, -1.0, -1.0, np.full((40, 40), -1, dtype=np.int8))
    r = Relocaliser(CFG.recovery, CFG.laser.mount_x_m)
    r.start(0.0, Pose2D(), Pose2D(), empty)
    assert r.solve(Pose2D()).reason == "the map holds too few walls"
    r.start(0.0, Pose2D(), Pose2D(), GroundTruth(DISTINCT, START).as_grid())
    res = r.solve(Pose2D())
    assert not res.accepted and "distinct returns" in res.reason
    assert not r.active
    far = Pose2D(30.0, 30.0, 0.0)  # the window holds no wall at all
    r.start(0.0, Pose2D(), far, GroundTruth(DISTINCT, START).as_grid(size_m=80.0))
    for odom, scan in turn(DISTINCT, Pose2D(1.9, 1.3, 0.4), Pose2D()):
        r.add(scan, odom)
    res = r.solve(Pose2D())
    assert not res.accepted and "near a wall" in res.reason


def test_the_turn_ends_when_complete_or_blocked() -> None:
    r = Relocaliser(CFG.recovery, CFG.laser.mount_x_m)
    r.start(10.0, Pose2D(), Pose2D(), GroundTruth(DISTINCT, START).as_grid())
    assert r.command().angular_z == CFG.recovery.reloc_turn_radps and not r.gathered(11.0)
    limit = 2 * math.radians(CFG.recovery.reloc_turn_deg) / CFG.recovery.reloc_turn_radps + 2
    assert r.gathered(10.0 + limit)


def test_a_restarted_turn_forgets_the_scans_of_the_place_it_was_moved_from() -> None:
    grid = GroundTruth(DISTINCT, START).as_grid()
    first, now = Pose2D(1.9, 1.3, 0.4), Pose2D(2.6, 2.3, 1.0)  # world poses, 1.2 m apart
    believed = START.inverse().compose(first)  # the estimate when the pose was lost
    r = Relocaliser(CFG.recovery, CFG.laser.mount_x_m)
    odom0 = Pose2D(3.0, -1.0, 0.7)
    r.start(5.0, odom0, believed, grid)
    for odom, scan in turn(DISTINCT, first, odom0)[:25]:  # most of a turn, then moved
        r.add(scan, odom)
    odom1 = odom0.compose(Pose2D(0.0, 0.0, 1.3))  # odometry saw only the turning
    r.restart(9.0, odom1, "moved")
    assert r.active and r.started_s == 9.0 and r.lost_s == 5.0 and r.turned_rad == 0.0
    assert not r.gathered(9.0 + 5.0)  # the turn's clock starts again
    scans = turn(DISTINCT, now, odom1)
    for odom, scan in scans:
        r.add(scan, odom)
    res = r.solve(scans[-1][0])
    assert res.accepted, res.reason
    err = res.pose.relative_to(START.inverse().compose(now))
    assert math.hypot(err.x_m, err.y_m) < 0.05 and abs(err.yaw_rad) < math.radians(2.0)
    assert [x["t_s"] for x in r.restarts] == [9.0]


def test_moved_more_often_than_allowed_the_attempt_fails_without_a_search() -> None:
    r = Relocaliser(CFG.recovery, CFG.laser.mount_x_m)
    r.start(0.0, Pose2D(), Pose2D(), GroundTruth(DISTINCT, START).as_grid())
    for k in range(CFG.recovery.reloc_max_restarts):
        r.restart(1.0 + k, Pose2D(), "moved")
        assert not r.gathered(1.0 + k)
    r.restart(9.0, Pose2D(), "odometry: jumped")
    assert r.gathered(9.0)
    res = r.solve(Pose2D())
    assert not res.accepted and "odometry: jumped" in res.reason
    assert len(r.restarts) == CFG.recovery.reloc_max_restarts + 1
