"""The report's rules, one by one, on synthetic observations (no simulator)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.explore.grid import GridExplorer
from mazebot.explore.perception_grid import (
    BLOCKED,
    UNEXPLORED,
    PerceptionGrid,
    grid_direction,
)
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Observation, Odometry, Pose2D
from mazebot.plugins import make_strategy
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()
GC = CFG.strategies.grid
MAP = OccupancyGrid(0.05, -1.0, -1.0, np.full((40, 40), -1, dtype=np.int8))
MID = GC.grid_size // 2


def scan(t_s: float, range_m: float | None = 3.0) -> LaserScan:
    c = CFG.laser
    return scan_from_config(c, t_s, np.full(c.beams, np.nan if range_m is None else range_m))


def obs(
    t_s: float,
    x: float = 0.0,
    y: float = 0.0,
    yaw: float = 0.0,
    range_m: float | None = 3.0,
    bumpers: tuple[bool, bool, bool] = (False, False, False),
) -> Observation:
    p = Pose2D(x, y, yaw)
    return Observation(t_s, Odometry(t_s, p), scan(t_s, range_m), True, bumpers, p)


def fresh(cfg: MazebotConfig = CFG) -> GridExplorer:
    return GridExplorer(cfg.strategies.grid, cfg.contest, np.random.default_rng(0))


def test_registered_and_telemetry_is_json():
    s = make_strategy("grid", CFG, np.random.default_rng(0))
    out = s.step(obs(0.0), MAP, 0.0)
    tele = out.telemetry
    json.dumps(tele)
    assert len(tele["perception_grid"]) == 20 and len(tele["perception_grid"][0]) == 20
    assert len(tele["neighbour_scores"]) == 8
    assert tele["robot_cell"] == [MID, MID] and 0 <= tele["direction"] <= 7
    assert tele["perception_grid"][MID][MID] == 1 and tele["perception_grid_version"] == 1
    again = s.step(obs(0.1), MAP, 0.1).telemetry
    assert again["perception_grid_version"] == 1  # nothing changed
    for key in ("mode", "posX", "posY", "yaw", "grid_x", "grid_y", "bumper_maneuver"):
        assert key in tele


def test_grid_directions_are_45_degree_sectors_counter_clockwise():
    assert grid_direction(0.0) == 0
    assert grid_direction(math.radians(22.0)) == 0
    assert grid_direction(math.radians(23.0)) == 1
    assert grid_direction(math.pi / 2) == 2
    assert grid_direction(math.pi) == 4
    assert grid_direction(-math.pi / 2) == 6
    assert grid_direction(math.radians(-23.0)) == 7


def test_start_is_mid_grid_and_cells_are_half_metres():
    pg = PerceptionGrid(20, 0.5, 7)
    assert pg.cell_of(0.0, 0.0) == (10, 10)
    assert pg.cell_of(0.24, -0.24) == (10, 10)
    assert pg.cell_of(0.26, 0.0) == (11, 10)
    assert pg.cell_of(-0.76, 0.0) == (8, 10)


def test_facing_an_unexplored_cell_with_a_clear_front_goes_on():
    s = fresh()
    out = s.step(obs(0.0), MAP, 0.0)
    assert out.status == "exploring"
    assert out.twist.linear_x == pytest.approx(GC.lin_fast_mps)
    assert out.twist.angular_z == 0.0


def test_front_blocked_by_the_laser_starts_a_search_rotating_right():
    s = fresh()
    out = s.step(obs(0.0, range_m=0.6), MAP, 0.0)
    assert out.status == "searching"
    assert out.twist.linear_x == 0.0 and out.twist.angular_z == pytest.approx(-GC.turn_radps)


def test_facing_a_blocked_neighbour_starts_a_search():
    s = fresh()
    s.step(obs(0.0), MAP, 0.0)
    s.pg.cells[MID + 1, MID] = BLOCKED  # the neighbour ahead (direction 0)
    out = s.step(obs(0.1), MAP, 0.1)
    assert out.status == "searching" and out.twist.linear_x == 0.0


def test_one_unknown_neighbour_on_the_left_rotates_left():
    s = fresh()
    s.step(obs(0.0), MAP, 0.0)
    for d, (dx, dy) in enumerate(
        ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1))
    ):
        if d != 2:  # only the neighbour at +90° (left) stays unexplored
            s.pg.cells[MID + dx, MID + dy] = 1
    out = s.step(obs(0.1), MAP, 0.1)
    assert out.status == "searching"
    assert out.twist.angular_z == pytest.approx(GC.turn_radps)  # counter-clockwise = left
    s2 = fresh()
    s2.step(obs(0.0), MAP, 0.0)
    for d, (dx, dy) in enumerate(
        ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1))
    ):
        if d != 6:  # only the right one
            s2.pg.cells[MID + dx, MID + dy] = 1
    assert s2.step(obs(0.1), MAP, 0.1).twist.angular_z == pytest.approx(-GC.turn_radps)


def test_search_ends_facing_an_unexplored_cell_and_marks_passed_directions_blocked():
    s = fresh()
    s.step(obs(0.0, range_m=0.6), MAP, 0.0)  # blocked ahead: search, rotating right
    # rotate clockwise to direction 7 (-45°), still blocked: direction 0 was the start (kept)
    s.step(obs(0.1, yaw=math.radians(-45), range_m=0.6), MAP, 0.1)
    # on to direction 6 with the front clear: go; direction 7 was passed over -> blocked
    out = s.step(obs(0.2, yaw=math.radians(-90)), MAP, 0.2)
    assert s.pg.cells[MID + 1, MID - 1] == BLOCKED
    assert s.pg.cells[MID + 1, MID] == UNEXPLORED
    assert out.status == "exploring" and out.twist.linear_x > 0


def test_all_neighbours_known_goes_on_even_when_facing_a_visited_cell():
    s = fresh()
    s.step(obs(0.0), MAP, 0.0)
    s.pg.cells[MID - 1 : MID + 2, MID - 1 : MID + 2] = 1
    out = s.step(obs(0.1), MAP, 0.1)
    assert out.status == "exploring" and out.twist.linear_x > 0


def test_a_cell_visited_three_times_goes_on():
    s = fresh()
    s.step(obs(0.0), MAP, 0.0)
    s.pg.cells[MID + 1, MID] = 1  # facing a visited cell, other neighbours unknown
    assert s.step(obs(0.1), MAP, 0.1).status == "searching"
    s2 = fresh()
    s2.step(obs(0.0), MAP, 0.0)
    s2.pg.cells[MID + 1, MID] = 1
    s2.pg.cells[MID, MID] = GC.revisit_go
    assert s2.step(obs(0.1), MAP, 0.1).status == "exploring"


def test_stuck_timer_marks_the_neighbours_blocked():
    s = fresh()
    t = 0.0
    while t <= GC.stuck_s - 0.1:
        s.step(obs(t, range_m=0.6), MAP, t)
        t = round(t + 0.1, 6)
    assert np.count_nonzero(s.pg.cells == BLOCKED) == 0
    s.step(obs(GC.stuck_s + 0.1, range_m=0.6), MAP, GC.stuck_s + 0.1)
    block = s.pg.cells[MID - 1 : MID + 2, MID - 1 : MID + 2].copy()
    assert np.count_nonzero(block == BLOCKED) == 8 and block[1, 1] == 1


def test_the_fourth_visit_flips_the_rotation_direction():
    s = fresh()
    t = 0.0
    xs = [0.0, 0.5, 0.0, 0.5, 0.0, 0.5, 0.0]  # cell (10,10) visited 1, 2, 3, 4 times
    for i, x in enumerate(xs):
        s.step(obs(t, x=x), MAP, t)
        t += 0.1
        if i < 6:
            assert s.default_rotation_direction == 1, i
    assert s.pg.cells[MID, MID] == 4
    assert s.default_rotation_direction == -1
    out = s.step(obs(t, x=0.0, range_m=0.6), MAP, t)  # a search now turns left
    assert out.twist.angular_z == pytest.approx(GC.turn_radps)


def test_centre_bump_backs_up_for_two_seconds_and_nothing_else_acts():
    s = fresh()
    s.step(obs(0.0), MAP, 0.0)
    out = s.step(obs(0.1, bumpers=(False, True, False)), MAP, 0.1)
    assert out.status == "bumper"
    t = 0.2
    while t < 0.1 + GC.center_back_s - 1e-6:
        # a side wall that would trigger wall avoidance, a blocked front that would search
        out = s.step(obs(t, range_m=0.5), MAP, t)
        assert out.status == "bumper"
        assert out.twist.linear_x == pytest.approx(-GC.bumper_lin_mps)
        assert out.twist.angular_z == 0.0
        t = round(t + 0.1, 6)
    out = s.step(obs(t), MAP, t)
    assert out.status != "bumper" and out.twist.linear_x >= 0


def test_left_bump_backs_turns_away_then_goes_forward():
    s = fresh()
    got = []
    t = 0.0
    out = s.step(obs(t, bumpers=(True, False, False)), MAP, t)
    got.append((out.twist.linear_x, out.twist.angular_z))
    for _ in range(29):
        t = round(t + 0.1, 6)
        out = s.step(obs(t), MAP, t)
        assert out.status == "bumper"
        got.append((out.twist.linear_x, out.twist.angular_z))
    v = GC.bumper_lin_mps
    assert got[0] == (-v, 0.0) and got[14] == (-v, 0.0)
    assert got[15] == (-v, -GC.turn_radps) and got[19] == (-v, -GC.turn_radps)
    assert got[20] == (v, 0.0) and got[29] == (v, 0.0)
    out = s.step(obs(3.0), MAP, 3.0)
    assert out.status != "bumper"


def test_no_scan_before_150_s_then_one():
    s = fresh()
    t = 0.0
    x = 0.0
    while t < GC.first_scan_s - 0.05:
        out = s.step(obs(t, x=x), MAP, t)
        assert out.status != "scanning"
        t = round(t + 0.1, 6)
    out = s.step(obs(t, x=x), MAP, t)
    assert out.status == "scanning"
    assert out.twist.linear_x == 0.0 and out.twist.angular_z == pytest.approx(GC.scan_radps)


def test_a_scan_turns_a_full_circle_and_nothing_else_acts():
    s = fresh()
    s.step(obs(GC.first_scan_s), MAP, GC.first_scan_s)
    yaw, t = 0.0, GC.first_scan_s
    n = 0
    while True:
        t = round(t + 0.1, 6)
        yaw += GC.scan_radps * 0.1
        out = s.step(obs(t, yaw=yaw, bumpers=(False, True, False)), MAP, t)
        n += 1
        if out.status != "scanning":
            break
        assert out.twist.linear_x == 0.0
    assert yaw >= 2 * math.pi - 1e-6 and n < 130


def test_scan_marks_directions_never_open_as_blocked():
    s = fresh()
    t = GC.first_scan_s
    s.step(obs(t), MAP, t)
    yaw = 0.0
    while s.scanning:
        t = round(t + 0.1, 6)
        yaw += GC.scan_radps * 0.1
        d = grid_direction(yaw)
        s.step(obs(t, yaw=yaw, range_m=0.5 if d in (2, 3) else 3.0), MAP, t)
    assert s.pg.cells[MID, MID + 1] == BLOCKED  # direction 2
    assert s.pg.cells[MID - 1, MID + 1] == BLOCKED  # direction 3
    assert s.pg.cells[MID - 1, MID] == UNEXPLORED  # direction 4 was open


@pytest.mark.parametrize(
    ("all_m", "v"), [(1.0, 0.2), (0.79, 0.15), (0.56, 0.15), (0.54, 0.1), (None, 0.1)]
)
def test_speed_steps(all_m, v):
    s = fresh()
    s.pg.cells[:, :] = UNEXPLORED
    c = CFG.laser
    r = np.full(c.beams, 3.0)
    r[:5] = np.nan if all_m is None else all_m  # a close reading at the edge of the view
    sc = LaserScan(0.0, c.angle_min_rad, 0.52, c.angle_increment_rad, 0.45, 10.0, r)
    o = Observation(0.0, Odometry(0.0, Pose2D()), sc, True, (False, False, False), Pose2D())
    out = s.step(o, MAP, 0.0)
    assert out.twist.linear_x == pytest.approx(v if all_m is not None else 0.2)


def test_wall_avoidance_steers_away_from_one_side_only():
    c = CFG.laser
    a = np.degrees(c.angle_min_rad + c.angle_increment_rad * np.arange(c.beams))

    def run(left_m: float, right_m: float) -> float:
        r = np.full(c.beams, 3.0)
        r[(a >= 17.5) & (a <= 30)] = left_m
        r[(a <= -17.5) & (a >= -30)] = right_m
        sc = LaserScan(0.0, c.angle_min_rad, 0.52, c.angle_increment_rad, 0.45, 10.0, r)
        o = Observation(0.0, Odometry(0.0, Pose2D()), sc, True, (False, False, False), Pose2D())
        return fresh().step(o, MAP, 0.0).twist.angular_z

    assert run(0.6, 3.0) == pytest.approx(-GC.avoid_radps)
    assert run(3.0, 0.6) == pytest.approx(GC.avoid_radps)
    assert run(0.6, 1.0) == 0.0  # both under 1.7 × min_dist: a tight passage, no correction
    assert run(3.0, 3.0) == 0.0
