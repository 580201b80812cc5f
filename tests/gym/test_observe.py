"""The observation pieces: NaN beams, the egocentric map crop, action sanitising."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.gym.config import GymConfig
from mazebot.gym.observe import Observer, action_space, action_twist, ego_crop
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Odometry, Pose2D, Twist
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()


def grid_with_cell(x_m: float, y_m: float) -> OccupancyGrid:
    """A free 4 × 4 m map around the origin with one occupied cell holding (x_m, y_m)."""
    res, n = 0.05, 80
    data = np.full((n, n), FREE, dtype=np.int8)
    g = OccupancyGrid(res, -2.0, -2.0, data)
    r, c = g.world_to_cell(np.array(x_m), np.array(y_m))
    data[int(r), int(c)] = OCCUPIED
    return g


def crop(grid: OccupancyGrid, pose: Pose2D, n: int) -> np.ndarray:
    out = np.empty((n, n), dtype=np.int8)
    ego_crop(grid.data, grid.origin_x_m, grid.origin_y_m, grid.resolution_m,
             pose.x_m, pose.y_m, pose.yaw_rad, out)  # fmt: skip
    return out


@pytest.mark.parametrize("yaw_deg", [0.0, 90.0, -135.0])
def test_crop_is_egocentric(yaw_deg: float) -> None:
    """An obstacle 0.5 m ahead of the robot lands 10 cells ahead of the centre, in the centre
    row pair, whatever the heading; one 0.5 m to its left lands 10 rows up."""
    yaw = math.radians(yaw_deg)
    pose = Pose2D(0.31, -0.27, yaw)
    n = 32
    ahead = grid_with_cell(pose.x_m + 0.5 * math.cos(yaw), pose.y_m + 0.5 * math.sin(yaw))
    rows, cols = np.nonzero(crop(ahead, pose, n) == OCCUPIED)
    assert set(rows) <= {15, 16} and set(cols) <= {25, 26} and len(rows) >= 1
    left = grid_with_cell(pose.x_m - 0.5 * math.sin(yaw), pose.y_m + 0.5 * math.cos(yaw))
    rows, cols = np.nonzero(crop(left, pose, n) == OCCUPIED)
    assert set(rows) <= {25, 26} and set(cols) <= {15, 16} and len(rows) >= 1


def test_crop_off_the_map_is_unknown() -> None:
    g = grid_with_cell(0.0, 0.0)
    out = crop(g, Pose2D(1.9, 0.0, 0.0), 40)  # half the crop (1 m) sticks out beyond x = 2 m
    assert np.all(out[:, 35:] == UNKNOWN)
    assert np.all(out[:, :18] == FREE)


def test_nan_beams_read_as_the_documented_value() -> None:
    ranges = np.full(CFG.laser.beams, 2.0)
    ranges[:10] = np.nan
    scan = scan_from_config(CFG.laser, 0.0, ranges)
    obs = Observer(CFG, GymConfig(nan_range_m=10.0, map_crop_cells=8))(
        scan, Odometry(0.0, Pose2D(1.0, 2.0, 0.5), Twist(0.1, -0.2)), (False, True, False),
        grid_with_cell(0.0, 0.0), Pose2D(),
    )  # fmt: skip
    assert obs["scan"].dtype == np.float32
    assert np.all(obs["scan"][:10] == 10.0) and np.all(obs["scan"][10:] == np.float32(2.0))
    assert not np.shares_memory(obs["scan"], scan.ranges)
    np.testing.assert_allclose(obs["odom_pose"], [1.0, 2.0, 0.5], rtol=1e-6)
    np.testing.assert_allclose(obs["odom_velocity"], [0.1, -0.2], rtol=1e-6)
    assert obs["bumpers"].tolist() == [0, 1, 0]
    assert obs["map"].shape == (8, 8)
    space = Observer(CFG, GymConfig(nan_range_m=10.0, map_crop_cells=8)).space
    assert space.contains(obs)


def test_no_map_crop_when_zero() -> None:
    space = Observer(CFG, GymConfig(map_crop_cells=0)).space
    assert "map" not in space.spaces


def test_actions_are_clipped_and_sanitised() -> None:
    box = action_space(CFG)
    assert box.high.tolist() == pytest.approx(
        [CFG.robot.max_linear_mps, CFG.robot.max_angular_radps]
    )
    assert action_twist(np.array([5.0, -9.0]), box) == Twist(
        pytest.approx(CFG.robot.max_linear_mps), pytest.approx(-CFG.robot.max_angular_radps)
    )
    assert action_twist(np.array([np.nan, np.inf]), box) == Twist(0.0, 0.0)
    with pytest.raises(ValueError, match="expected 2 numbers"):
        action_twist(np.zeros(3), box)
