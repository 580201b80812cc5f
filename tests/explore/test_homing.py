"""Return home: after exploring, the robot drives back to its start pose under the governor."""

from __future__ import annotations

import math

from mazebot.config import MazebotConfig
from mazebot.explore.homing import ReturnHome
from mazebot.runner import Episode, RunSpec
from mazebot.world.random_maze import random_world


def test_the_robot_drives_back_to_its_start_after_exploring() -> None:
    spec = RunSpec(random_world(4), strategy="frontier", mapper="truth", seed=4, time_s=300.0)
    ep = Episode(spec)
    for _ in range(400):  # 40 s of exploring takes it away from the start
        frame = ep.step()
    away = frame.true_pose_map
    assert math.hypot(away.x_m, away.y_m) > 0.8
    ep.brain.strategy = ReturnHome(MazebotConfig().strategies.frontier)
    statuses = []
    for _ in range(1500):
        frame = ep.step()
        statuses.append(frame.status)
        if ep.done:
            break
    assert ep.done and frame.strategy_state["mode"] == "home", statuses[-20:]
    home = frame.true_pose_map  # the pose it stopped at: done is decided standing still
    assert math.hypot(home.x_m, home.y_m) < 0.25
    assert abs(home.yaw_rad) < 0.2
    assert ep.collisions == 0 and ep.violations == 0  # the governor still rules
