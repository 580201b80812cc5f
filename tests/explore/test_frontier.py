"""Frontier search (pure) and the frontier strategy's behaviour."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.explore.frontier_search import search
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Odometry, Pose2D
from mazebot.plugins import make_strategy
from mazebot.runner import RunSpec, run_episode
from mazebot.world.model import Box, World

KW = {"inflation_m": 0.19, "comfort_m": 0.45, "wall_penalty": 8.0, "unknown_ok_m": 0.5}


def corridor() -> OccupancyGrid:
    """A 1 m wide corridor from x = −0.5 to 1.5 m, open (unknown) at both ends."""
    d = np.full((100, 100), -1, np.int8)
    d[40:60, 40:80] = 0
    d[39, 38:82] = 100
    d[60, 38:82] = 100
    return OccupancyGrid(0.05, -2.5, -2.5, d)


def test_corridor_has_a_frontier_at_each_end() -> None:
    res = search(corridor(), Pose2D(0.0, 0.0, 0.0), **KW)
    xs = sorted(f.goal_x_m for f in res.frontiers)
    assert xs[0] == pytest.approx(-0.475) and xs[-1] == pytest.approx(1.475)
    right = max(res.frontiers, key=lambda f: f.goal_x_m)
    assert right.path_cost_m == pytest.approx(1.45, abs=0.1)
    assert abs(math.cos(right.look_yaw_rad) - 1.0) < 0.1  # it looks on, along the corridor
    path = res.path_to(right.goal_x_m, right.goal_y_m)
    assert path[0] == pytest.approx((0.025, 0.025)) and path[-1][0] == pytest.approx(1.475)
    assert not any(res.is_lethal(x, y) for x, y in path)
    assert res.is_lethal(0.5, 0.45)  # 0.05 m from the wall


def test_a_closed_known_room_has_no_frontier() -> None:
    d = np.full((60, 60), 100, np.int8)
    d[5:55, 5:55] = 0
    res = search(OccupancyGrid(0.05, -1.5, -1.5, d), Pose2D(0.0, 0.0, 0.0), **KW)
    assert res.frontiers == ()


def test_a_remembered_bump_blocks_the_way() -> None:
    free = search(corridor(), Pose2D(0.0, 0.0, 0.0), **KW)
    assert any(f.goal_x_m > 1.0 for f in free.frontiers)
    blocked = search(corridor(), Pose2D(0.0, 0.0, 0.0), **KW,
                     extra_obstacles=tuple((0.7, y) for y in np.arange(-0.5, 0.5, 0.05)))  # fmt: skip
    assert not any(f.goal_x_m > 1.0 for f in blocked.frontiers)


def test_strategy_starts_with_a_look_around() -> None:
    s = make_strategy("frontier", MazebotConfig(), np.random.default_rng(0))
    obs = Observation(0.0, Odometry(0.0, Pose2D()), None, False, (False, False, False), Pose2D())
    out = s.step(obs, corridor(), 0.0)
    assert out.status == "scanning" and out.twist.angular_z > 0 and out.twist.linear_x == 0


def test_strategy_backs_off_after_a_bump() -> None:
    s = make_strategy("frontier", MazebotConfig(), np.random.default_rng(0))
    obs = Observation(5.0, Odometry(5.0, Pose2D()), None, False, (False, True, False), Pose2D())
    out = s.step(obs, corridor(), 5.0)
    assert out.status == "bumper" and out.twist.linear_x < 0


@pytest.mark.parametrize(("range_m", "kept"), [(3.0, False), (0.3, True), (math.nan, True)])
def test_a_contact_point_the_scan_sees_through_is_forgotten(range_m: float, kept: bool) -> None:
    from mazebot.sim.laser import scan_from_config

    cfg = MazebotConfig()
    s = make_strategy("frontier", cfg, np.random.default_rng(0))
    press = Observation(5.0, Odometry(5.0, Pose2D()), None, False, (False, True, False), Pose2D())
    s.step(press, corridor(), 5.0)
    # three points over the centre bumper's span, just outside the edge (obstacle_memory)
    assert s.contacts.points()[1] == (pytest.approx(0.198), pytest.approx(0.0))
    assert len(s.contacts) == 3
    # later, from 0.5 m behind, the centre beam reads `range_m` (a stuck bumper: 3 m)
    scan = scan_from_config(cfg.laser, 9.0, np.full(cfg.laser.beams, range_m))
    at = Pose2D(-0.5, 0.0, 0.0)
    s.step(Observation(9.0, Odometry(9.0, at), scan, True, (False,) * 3, at), corridor(), 9.0)
    assert bool(len(s.contacts)) == kept


def test_explores_a_small_maze_and_says_done() -> None:
    world = World(3.0, 3.0, (Box(1.5, 1.5, 1.2, 0.3, 0.0),), Pose2D(0.5, 0.5, 0.0), "small")
    r = run_episode(RunSpec(world, strategy="frontier", mapper="truth", seed=1, time_s=300))
    assert r.end_reason == "done"
    assert r.measures["coverage"] > 0.95
    assert r.measures["violations"] == 0
