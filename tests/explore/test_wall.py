"""The right-hand wall follower on hand-built maps (no simulator)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.explore.wall import WallFollower
from mazebot.mapping.grid import FREE, OCCUPIED, OccupancyGrid
from mazebot.msgs import LaserScan, Observation, Odometry, Pose2D
from mazebot.plugins import make_strategy

CFG = MazebotConfig()
WC = CFG.strategies.wall
RES = 0.05


def grid_with(mask_fn) -> OccupancyGrid:
    n = 160  # 8 m square centred on the origin
    g = OccupancyGrid(RES, -4.0, -4.0, np.full((n, n), FREE, dtype=np.int8))
    xs, ys = g.cell_centres()
    data = g.data.copy()
    data[mask_fn(xs, ys)] = OCCUPIED
    return OccupancyGrid(RES, -4.0, -4.0, data)


def far_scan(t_s: float) -> LaserScan:
    c = CFG.laser
    return LaserScan(
        t_s, c.angle_min_rad, 0.52, c.angle_increment_rad, 0.45, 10.0, np.full(c.beams, 9.9)
    )


def obs(t_s: float, pose: Pose2D, bumpers=(False, False, False)) -> Observation:
    return Observation(t_s, Odometry(t_s, pose), far_scan(t_s), True, bumpers, pose)


def follower() -> WallFollower:
    return WallFollower(CFG.strategies.wall, CFG.robot, CFG.laser, np.random.default_rng(0))


def wall_below(y_m: float):
    return lambda xs, ys: (ys < y_m) & (ys > y_m - 0.2)


def test_registered_and_telemetry():
    s = make_strategy("wall", CFG, np.random.default_rng(0))
    out = s.step(obs(0.0, Pose2D()), grid_with(wall_below(-WC.target_m)), 0.0)
    json.dumps(out.telemetry)
    assert out.telemetry["mode"] == "follow"
    assert out.telemetry["target_m"] == WC.target_m
    assert out.telemetry["side_distance_m"] == pytest.approx(WC.target_m, abs=RES)


def test_at_the_target_distance_it_goes_straight():
    out = follower().step(obs(0.0, Pose2D()), grid_with(wall_below(-WC.target_m)), 0.0)
    assert out.twist.linear_x > 0 and abs(out.twist.angular_z) < 0.15


def test_too_far_turns_right_too_near_turns_left():
    far = follower().step(obs(0.0, Pose2D()), grid_with(wall_below(-0.8)), 0.0)
    near = follower().step(obs(0.0, Pose2D()), grid_with(wall_below(-0.32)), 0.0)
    assert far.twist.angular_z < -0.1
    assert near.twist.angular_z > 0.1


def test_blocked_front_turns_left_in_place():
    g = grid_with(lambda xs, ys: (wall_below(-WC.target_m)(xs, ys)) | ((xs > 0.4) & (xs < 0.6)))
    out = follower().step(obs(0.0, Pose2D()), g, 0.0)
    assert out.telemetry["mode"] == "turn"
    assert out.twist.linear_x == 0.0 and out.twist.angular_z > 0


def test_no_wall_seeks_straight():
    out = follower().step(obs(0.0, Pose2D()), grid_with(lambda xs, ys: xs > 100), 0.0)
    assert out.telemetry["mode"] == "seek"
    assert out.twist.linear_x == pytest.approx(WC.speed_mps) and out.twist.angular_z == 0.0


def test_losing_the_wall_arcs_right():
    w = follower()
    w.step(obs(0.0, Pose2D()), grid_with(wall_below(-WC.target_m)), 0.0)
    out = w.step(obs(0.1, Pose2D()), grid_with(lambda xs, ys: xs > 100), 0.1)
    assert out.telemetry["mode"] == "find"
    assert out.twist.linear_x > 0 and out.twist.angular_z < 0


def test_bump_backs_off_then_turns_left():
    w = follower()
    g = grid_with(wall_below(-WC.target_m))
    out = w.step(obs(0.0, Pose2D(), bumpers=(False, True, False)), g, 0.0)
    assert out.status == "bumper" and out.twist.linear_x < 0


def test_no_progress_starts_an_escape():
    w = follower()
    g = grid_with(lambda xs, ys: (np.abs(xs) > 0.45) | (np.abs(ys) > 0.45))  # a tight box
    modes = set()
    for i in range(int((WC.progress_window_s + 2.0) / 0.1)):
        out = w.step(obs(i * 0.1, Pose2D(0.0, 0.0, 0.05 * i)), g, i * 0.1)
        modes.add(out.telemetry["mode"])
    assert "escape" in modes or "leave" in modes


def test_circles_a_cylinder_at_the_target_distance_without_oscillating():
    """Kinematic closed loop: a unicycle at ≤ 0.1 m/s (what the governor allows near it)."""
    r_cyl = 0.3
    g = grid_with(lambda xs, ys: np.hypot(xs, ys) <= r_cyl)
    w = follower()
    x, y, yaw = 0.0, r_cyl + WC.target_m, 0.0  # cylinder on the right
    dists, rates = [], []
    dt = 0.1
    turned = 0.0
    t = 0.0
    while turned < 2 * math.pi and t < 200:
        out = w.step(obs(t, Pose2D(x, y, yaw)), g, t)
        v = max(-0.1, min(0.1, out.twist.linear_x))
        om = out.twist.angular_z
        x += v * math.cos(yaw) * dt
        y += v * math.sin(yaw) * dt
        yaw += om * dt
        prev = math.atan2(y - v * math.sin(yaw) * dt, x - v * math.cos(yaw) * dt)
        turned += abs(math.remainder(math.atan2(y, x) - prev, 2 * math.pi))
        t += dt
        if t > 10:  # after settling
            dists.append(math.hypot(x, y))
            rates.append(om)
    assert turned >= 2 * math.pi, "did not go around"
    d = np.array(dists)
    assert np.all(np.abs(d - (r_cyl + WC.target_m)) < 0.12)
    sign = np.sign(np.where(np.abs(rates) > 0.05, rates, 0.0))
    sign = sign[sign != 0]
    flips = int(np.sum(np.diff(sign) != 0))
    assert flips <= 2, f"yaw rate swung left/right {flips} times"
    assert float(np.std(rates)) < 0.08
