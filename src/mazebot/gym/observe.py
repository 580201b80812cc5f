"""The environment's spaces and the observation built from one tick of the robot's senses.

Observation (a `Dict`; every array is new on every call, never a view of the robot's state):
- ``scan``: float32 (beams,), the latest Kinect scan in metres, beam i at angle
  ``laser.angle_min_rad + i·laser.angle_increment_rad`` in the laser frame; NaN (no valid
  return: closer than ``range_min_m`` or beyond ``range_max_m``) reads as ``nan_range_m``.
- ``odom_pose``: float32 (3,), odometry x_m, y_m (odom frame = the start pose; clipped to the
  map's half side, ``mapper.size_m / 2``) and yaw_rad in [−π, π).
- ``odom_velocity``: float32 (2,), linear_x m/s and angular_z rad/s as odometry reports them.
- ``bumpers``: int8 (3,), left, center, right pressed now (1) or not (0).
- ``map`` (when ``map_crop_cells`` > 0): int8 (n, n), the mapper's occupancy grid around its pose
  estimate in the robot's frame, nav_msgs codes (−1 unknown, 0 free, 100 occupied); cell
  (row, col) is the point x = (col − n/2 + ½)·res ahead, y = (row − n/2 + ½)·res to the left
  (row 0 = rightmost, as a map's row 0 is its lowest y): the robot sits at the centre facing
  +col. Cells off the map read unknown. Nearest-cell sampling at the map's resolution.

Action: float32 (2,), desired linear_x m/s and angular_z rad/s within the robot's hardware
limits (``robot.max_linear_mps``, ``robot.max_angular_radps``); out-of-range values are clipped,
non-finite ones read as 0.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from gymnasium import spaces

from mazebot.config import MazebotConfig
from mazebot.gym.config import GymConfig
from mazebot.mapping.grid import OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import LaserScan, Odometry, Pose2D, Twist


def action_space(config: MazebotConfig) -> spaces.Box:
    r = config.robot
    hi = np.array([r.max_linear_mps, r.max_angular_radps], dtype=np.float32)
    return spaces.Box(-hi, hi, dtype=np.float32)


def action_twist(action: np.ndarray, space: spaces.Box) -> Twist:
    """The desired twist of an action: non-finite parts read 0, the rest clipped to the box."""
    a = np.asarray(action, dtype=np.float64).reshape(-1)
    if a.shape != (2,):
        raise ValueError(f"action: expected 2 numbers (linear_x m/s, angular_z rad/s), got {a}")
    v, w = float(a[0]), float(a[1])
    vh, wh = float(space.high[0]), float(space.high[1])
    v = min(max(v, -vh), vh) if math.isfinite(v) else 0.0
    w = min(max(w, -wh), wh) if math.isfinite(w) else 0.0
    return Twist(v, w)


def observation_space(config: MazebotConfig, opts: GymConfig) -> spaces.Dict:
    las, rob = config.laser, config.robot
    half = config.mapper.size_m / 2
    parts: dict[str, spaces.Space] = {
        "scan": spaces.Box(
            0.0, max(las.range_max_m, opts.nan_range_m), (las.beams,), dtype=np.float32
        ),
        "odom_pose": spaces.Box(
            np.array([-half, -half, -math.pi], dtype=np.float32),
            np.array([half, half, math.pi], dtype=np.float32),
            dtype=np.float32,
        ),
        "odom_velocity": spaces.Box(
            np.array([-rob.max_linear_mps, -rob.max_angular_radps], dtype=np.float32),
            np.array([rob.max_linear_mps, rob.max_angular_radps], dtype=np.float32),
            dtype=np.float32,
        ),
        "bumpers": spaces.MultiBinary(3),
    }
    if opts.map_crop_cells > 0:
        n = opts.map_crop_cells
        parts["map"] = spaces.Box(UNKNOWN, OCCUPIED, (n, n), dtype=np.int8)
    return spaces.Dict(parts)


@numba.njit(cache=True)
def ego_crop(
    data: np.ndarray,
    origin_x_m: float,
    origin_y_m: float,
    resolution_m: float,
    x_m: float,
    y_m: float,
    yaw_rad: float,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Fill `out` (n × n int8) with the egocentric crop of `data` (layout: module docstring)."""
    n = out.shape[0]
    h, w = data.shape
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    fx, fy = (x_m - origin_x_m) / resolution_m, (y_m - origin_y_m) / resolution_m
    for row in range(n):
        left = row - n / 2 + 0.5
        for col in range(n):
            ahead = col - n / 2 + 0.5
            mc = math.floor(fx + c * ahead - s * left)
            mr = math.floor(fy + s * ahead + c * left)
            if 0 <= mr < h and 0 <= mc < w:
                out[row, col] = data[mr, mc]
            else:
                out[row, col] = UNKNOWN


class Observer:
    """Builds observations for one configuration."""

    def __init__(self, config: MazebotConfig, opts: GymConfig) -> None:
        self.space = observation_space(config, opts)
        self.nan_range_m = np.float32(opts.nan_range_m)
        self.half_m = config.mapper.size_m / 2
        self.vel_hi = (config.robot.max_linear_mps, config.robot.max_angular_radps)
        self.beams = config.laser.beams
        self.crop_cells = opts.map_crop_cells

    def __call__(
        self,
        scan: LaserScan | None,
        odom: Odometry,
        bumpers: tuple[bool, bool, bool],
        grid: OccupancyGrid,
        pose: Pose2D,
    ) -> dict[str, np.ndarray]:
        if scan is None:
            ranges = np.full(self.beams, self.nan_range_m, dtype=np.float32)
        else:
            r = np.asarray(scan.ranges, dtype=np.float32)
            ranges = np.where(np.isfinite(r), r, self.nan_range_m)
        p, t, h = odom.pose, odom.twist, self.half_m
        vh, wh = self.vel_hi
        obs = {
            "scan": ranges,
            "odom_pose": np.array(
                [min(max(p.x_m, -h), h), min(max(p.y_m, -h), h), p.yaw_rad], dtype=np.float32
            ),
            "odom_velocity": np.array(
                [min(max(t.linear_x, -vh), vh), min(max(t.angular_z, -wh), wh)], dtype=np.float32
            ),
            "bumpers": np.array(bumpers, dtype=np.int8),
        }
        if self.crop_cells > 0:
            crop = np.empty((self.crop_cells, self.crop_cells), dtype=np.int8)
            ego_crop(grid.data, grid.origin_x_m, grid.origin_y_m, grid.resolution_m,
                     pose.x_m, pose.y_m, pose.yaw_rad, crop)  # fmt: skip
            obs["map"] = crop
        return obs
